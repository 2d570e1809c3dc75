// The weighted cost J of a run's cost terms. The terms (CostTerms<T>, time averages
// so that weights are comparable across scenarios of any length) are accumulated in flight by
// MissionAccumulatorT (metrics/mission_accumulator.hpp), the same sums as the SPEC §6 metrics.
// A run that fails at t_f costs failure_penalty · (2 − t_f / T): more than any run that flies,
// and more the earlier it fails (DESIGN principle 7).
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>

#include "quadtune/metrics/mission_accumulator.hpp"
#include "quadtune/model/kinematics.hpp"
#include "quadtune/scalar.hpp"
#include "quadtune/sim/options.hpp"

namespace quadtune {

// What 1/s of command jitter costs by default.
inline constexpr double kDefaultJitterWeight = 0.3;

struct CostWeights {
  double position_itae = 1.0;
  double position_ise = 0.0;
  double position_iae = 0.0;
  double yaw_itae = 1.0;
  double yaw_ise = 0.0;
  double yaw_iae = 0.0;
  double effort = 1e-3;     // per V²: 1 V² of mean squared deviation costs like 1 mm of error
  double saturation = 0.1;  // 10 % of the time saturated costs like 1 cm
  double max_tilt_deg = 0.0;
  double command_jitter = kDefaultJitterWeight;  // per 1/s (flights with sensor noise only)
  double failure_penalty = 1000.0;               // J of a run that fails at its very end
};

// The terms of a finished run, from its SPEC §6 metrics.
inline CostTerms<double> cost_terms(const QuadrotorMetrics& m) {
  CostTerms<double> c;
  const double T = m.duration_s > 0.0 ? m.duration_s : 1.0;
  c.position_itae = m.position.itae / (0.5 * T * T);
  c.position_ise = m.position.ise / T;
  c.position_iae = m.position.iae / T;
  c.yaw_itae = m.yaw.itae / (0.5 * T * T);
  c.yaw_ise = m.yaw.ise / T;
  c.yaw_iae = m.yaw.iae / T;
  c.effort = m.effort_voltage / T;
  c.saturation = m.saturation_fraction();
  c.max_tilt_deg = m.max_tilt_rad * 180.0 / std::numbers::pi;
  return c;
}

// J of a run that flew to the end.
template <typename T>
T weighted_cost(const CostTerms<T>& c, const CostWeights& w) {
  return T(w.position_itae) * c.position_itae + T(w.position_ise) * c.position_ise +
         T(w.position_iae) * c.position_iae + T(w.yaw_itae) * c.yaw_itae +
         T(w.yaw_ise) * c.yaw_ise + T(w.yaw_iae) * c.yaw_iae + T(w.effort) * c.effort +
         T(w.saturation * c.saturation) + T(w.max_tilt_deg) * c.max_tilt_deg +
         T(w.command_jitter) * c.command_jitter;
}

// J of a run that failed at failure_time_s of duration_s.
inline double failure_cost(const CostWeights& w, double failure_time_s, double duration_s) {
  const double flown = duration_s > 0.0 ? std::clamp(failure_time_s / duration_s, 0.0, 1.0) : 0.0;
  return w.failure_penalty * (2.0 - flown);
}

}  // namespace quadtune
