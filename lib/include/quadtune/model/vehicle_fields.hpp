// The named scalar fields of VehicleParams, as spelt in JSON (DESIGN "config"): one table that
// the config reader, plant perturbations and reports share.
#pragma once

#include <span>
#include <string_view>

#include "quadtune/model/vehicle.hpp"

namespace quadtune {

struct VehicleField {
  std::string_view name;  // "mass", "Ix", "motor.beta0", ...
  double& (*ref)(VehicleParams&);
};

// Every field, top-level ones first, motor fields as "motor.<name>".
std::span<const VehicleField> vehicle_fields();

// The field called `name`, or nullptr.
const VehicleField* find_vehicle_field(std::string_view name);

}  // namespace quadtune
