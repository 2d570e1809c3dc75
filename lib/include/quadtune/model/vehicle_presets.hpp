// Built-in vehicles (DESIGN principle 12): `thesis` (the default, SPEC §3), `x500` (PX4's
// Holybro X500 simulation model) and `crazyflie` (the Bitcraze Crazyflie 2.x). Every number's
// source is named beside it in vehicle_presets.cpp.
//
//   VehicleParams v = *vehicle_preset("x500");   // X layout, first-order rotors
#pragma once

#include <optional>
#include <span>
#include <string_view>

#include "quadtune/model/vehicle.hpp"

namespace quadtune {

std::optional<VehicleParams> vehicle_preset(std::string_view name);
std::span<const std::string_view> vehicle_preset_names();  // thesis, x500, crazyflie

}  // namespace quadtune
