// The terms of a tuning cost for one run, and the weighted cost J built from them (issue 4).
//
// Every term is a time average so that the weights are comparable across scenarios of any
// length T (SPEC §6 integrals divided by their value for a unit error held over the run):
//   position_itae:  ∫ t |e| dt / (T²/2)   [m]     time-weighted mean position error
//   position_ise:   ∫ e² dt / T            [m²]
//   position_iae:   ∫ |e| dt / T           [m]
//   yaw_itae, yaw_ise, yaw_iae: the same of the wrapped yaw error [rad, rad²]
//   effort:         ∫ Σ (Vi − Vh)² dt / T  [V²]    (ideal rotors: of ωi − ωh, [rad²/s²])
//   saturation:     fraction of time any input is at 0 or its maximum [-]
//   max_tilt_deg:   peak angle between thrust axis and vertical [deg]
// A run that fails at t_f costs failure_penalty · (2 − t_f / T): more than any run that flies,
// and more the earlier it fails (DESIGN principle 7).
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>

#include "quadtune/metrics/quadrotor_metrics.hpp"
#include "quadtune/model/kinematics.hpp"
#include "quadtune/scalar.hpp"
#include "quadtune/sim/options.hpp"

namespace quadtune {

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
  double failure_penalty = 1000.0;  // J of a run that fails at its very end
};

template <typename T>
struct CostTerms {
  T position_itae = T(0.0), position_ise = T(0.0), position_iae = T(0.0);
  T yaw_itae = T(0.0), yaw_ise = T(0.0), yaw_iae = T(0.0);
  T effort = T(0.0);
  double saturation = 0.0;  // a time fraction: piecewise constant in the gains (zero gradient)
  T max_tilt_deg = T(0.0);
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
         T(w.saturation * c.saturation) + T(w.max_tilt_deg) * c.max_tilt_deg;
}

// J of a run that failed at failure_time_s of duration_s.
inline double failure_cost(const CostWeights& w, double failure_time_s, double duration_s) {
  const double flown = duration_s > 0.0 ? std::clamp(failure_time_s / duration_s, 0.0, 1.0) : 0.0;
  return w.failure_penalty * (2.0 - flown);
}

// Accumulates the cost terms during a run for any scalar (the Jet path of the tuner); it
// mirrors QuadrotorMetricsAccumulator term by term, so both give the same J in double.
template <typename T>
class CostTermsAccumulator {
 public:
  CostTermsAccumulator(const QuadReference& ref, double hover_input, double max_input)
      : ref_(ref), hover_(hover_input), max_(max_input) {}

  // One sample at time t over the step dt (left rectangle, as the metrics).
  void add(double t, const QuadState<T>& x, const QuadInput<T>& u, double dt) {
    using std::cos, std::sqrt;
    T sq(0.0);
    if (!ref_.attitude_mode) {
      const T ex = x[idx::x] - T(ref_.x.value(t)), ey = x[idx::y] - T(ref_.y.value(t));
      sq += ex * ex + ey * ey;
    }
    const T ez = x[idx::z] - T(ref_.z.value(t));
    sq += ez * ez;
    // |e| with a zero-safe derivative (sqrt'(0) is infinite).
    const T e = value_of(sq) > 0.0 ? sqrt(sq) : T(0.0);
    last_error_ = e;
    last_error_m_ = value_of(e);
    c_.position_ise += sq * dt;
    c_.position_iae += e * dt;
    c_.position_itae += e * (t * dt);
    const T ey = wrap_angle(x[idx::psi] - T(ref_.psi.value(t)));
    const T ay = abs_value(ey);
    c_.yaw_ise += ey * ey * dt;
    c_.yaw_iae += ay * dt;
    c_.yaw_itae += ay * (t * dt);
    bool saturated = false;
    for (int i = 0; i < 4; ++i) {
      const T dv = u[i] - T(hover_);
      c_.effort += dv * dv * dt;
      saturated = saturated || value_of(u[i]) <= 0.0 || value_of(u[i]) >= max_;
    }
    if (saturated) saturated_s_ += dt;
    const T cos_tilt = cos(x[idx::phi]) * cos(x[idx::theta]);
    if (value_of(cos_tilt) < min_cos_) {
      min_cos_ = value_of(cos_tilt);
      min_cos_tilt_ = cos_tilt;
    }
    duration_s_ += dt;
  }

  double last_position_error_m() const { return last_error_m_; }
  const T& last_position_error() const { return last_error_; }

  CostTerms<T> terms() const {
    using std::acos;
    CostTerms<T> c = c_;
    const double D = duration_s_ > 0.0 ? duration_s_ : 1.0;
    const T half_sq(0.5 * D * D);
    c.position_itae /= half_sq;
    c.yaw_itae /= half_sq;
    for (T* v : {&c.position_ise, &c.position_iae, &c.yaw_ise, &c.yaw_iae, &c.effort}) *v /= T(D);
    c.saturation = saturated_s_ / D;
    // acos' is infinite at 1: a run that never tilts has tilt 0 and no gradient.
    c.max_tilt_deg = min_cos_ < 1.0 ? acos(min_cos_tilt_) * T(180.0 / std::numbers::pi) : T(0.0);
    return c;
  }

 private:
  const QuadReference& ref_;
  double hover_, max_;
  CostTerms<T> c_;
  double saturated_s_ = 0.0, duration_s_ = 0.0, last_error_m_ = 0.0;
  double min_cos_ = 1.0;
  T min_cos_tilt_ = T(1.0);
  T last_error_ = T(0.0);
};

}  // namespace quadtune
