// Hover trim (SPEC §3 and §6): level attitude, zero velocity, every rotor at
//   ωh = sqrt(m g / (4 Kp))   and voltage   Vh = (β0 + β1 ωh + β2 ωh²) / b.
// For the thesis vehicle ωh ≈ 199.85 rad/s and Vh ≈ 6.739 V.
#pragma once

#include "quadtune/model/state.hpp"
#include "quadtune/model/vehicle.hpp"

namespace quadtune {

struct HoverTrim {
  double rotor_speed_rad_s = 0.0;                       // ωh
  double voltage = 0.0;                                 // Vh [V]
  QuadState<double> state = QuadState<double>::Zero();  // at the given position and yaw
};

// Trim for mass [kg] at position (x, y, z) [m] and yaw psi [rad].
HoverTrim hover_trim(const VehicleParams& v, double mass, double x = 0.0, double y = 0.0,
                     double z = 0.0, double psi = 0.0);
inline HoverTrim hover_trim(const VehicleParams& v) {
  return hover_trim(v, v.mass);
}

}  // namespace quadtune
