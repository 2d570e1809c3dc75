// Everything SPEC §6 measures on a quadrotor run, accumulated during the simulation without
// allocation (mission_accumulator.hpp): error integrals per axis, Euclidean and yaw; step metrics
// of every step of a piecewise reference; control effort; rotor saturation; peak tilt.
#pragma once

#include <array>
#include <vector>

#include "quadtune/metrics/error_integrals.hpp"
#include "quadtune/metrics/step_metrics.hpp"
#include "quadtune/model/state.hpp"
#include "quadtune/reference/scenario.hpp"

namespace quadtune {

struct QuadrotorMetrics {
  std::array<bool, 3> axis_tracked{true, true, true};  // x, y, z (x, y off in attitude mode)
  std::array<ErrorIntegrals, 3> axis;                  // x, y, z position error [m]
  ErrorIntegrals position;  // Euclidean position error over the tracked axes [m]
  ErrorIntegrals yaw;       // wrapped yaw error [rad]
  std::vector<StepMetrics> steps;
  double final_position_error_m = 0.0;
  bool inputs_are_voltages = true;  // false with ideal rotors: the input is rotor speed
  double effort_voltage = 0.0;  // ∫ Σ (Vi − Vh)² dt [V² s] (ideal rotors: of ωcmd − ωh)
  double effort_speed = 0.0;    // ∫ Σ (ωi − ωh)² dt [rad² / s]
  double saturated_time_s = 0.0;  // time with any input at its limit (0 or Vmax / ωmax)
  double allocation_limited_time_s = 0.0;
  double max_tilt_rad = 0.0;  // largest angle between thrust axis and vertical
  double duration_s = 0.0;

  double saturation_fraction() const {
    return duration_s > 0.0 ? saturated_time_s / duration_s : 0.0;
  }
  double allocation_limited_fraction() const {
    return duration_s > 0.0 ? allocation_limited_time_s / duration_s : 0.0;
  }
};

// Accumulated by MissionAccumulatorT (mission_accumulator.hpp), the one accumulator of a run.

}  // namespace quadtune
