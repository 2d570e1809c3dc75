// Everything SPEC §6 measures on a quadrotor run, accumulated during the simulation without
// allocation: error integrals per axis, Euclidean and yaw; step metrics of every step of a
// piecewise reference; control effort; rotor saturation; peak tilt.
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

// Accumulates QuadrotorMetrics for one scenario; the reference is the scenario's (raw, not
// pre-filtered: the metrics judge tracking of what the user asked for).
class QuadrotorMetricsAccumulator {
 public:
  // hover_input and max_input are Vh and Vmax, or ωh and ωmax when the inputs are rotor speeds.
  QuadrotorMetricsAccumulator(const Scenario& scenario, double hover_input,
                              double hover_speed_rad_s, double max_input,
                              bool inputs_are_voltages = true);

  // One sample at time t over the step dt. `allocation_limited`: the mixer had to cut a demand.
  void add(double t, const QuadState<double>& x, const QuadInput<double>& u,
           bool allocation_limited, double dt);
  // Position error [m] of the last sample (for the failure bound).
  double last_position_error() const { return last_position_error_; }

  // The metrics so far.
  const QuadrotorMetrics& metrics();

 private:
  const Scenario& scenario_;
  double hover_voltage_, hover_speed_, max_voltage_;
  double last_position_error_ = 0.0;
  double min_cos_tilt_ = 1.0;
  double max_tilt_bound_ = 0.0;  // acos(min_cos_tilt_): the record tilt [rad]
  QuadrotorMetrics m_;
  std::array<std::vector<size_t>, 4> axis_steps_;  // per axis x y z ψ: indices into m_.steps
  std::array<size_t, 4> cursor_{0, 0, 0, 0};       // per axis: the step being measured
};

}  // namespace quadtune
