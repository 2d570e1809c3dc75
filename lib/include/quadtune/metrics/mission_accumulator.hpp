// The one accumulator of a quadrotor mission, for any scalar (issue 11): the tuner's cost terms
// (in T, so a Jet run yields exact gradients of J) and the SPEC §6 metrics quadtune-sim reports
// come from the same sums, sampled on the simulation grid (left rectangle rule).
//
// Always: Euclidean position and wrapped yaw error integrals (ISE, IAE, ITAE), input effort,
// saturated time, peak tilt. With `spec_metrics` (double only): per-axis integrals, the step
// metrics of every step of a piecewise reference, rotor-speed effort, allocation-limited time.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <type_traits>
#include <vector>

#include "quadtune/metrics/quadrotor_metrics.hpp"
#include "quadtune/model/kinematics.hpp"
#include "quadtune/reference/scenario.hpp"
#include "quadtune/scalar.hpp"

namespace quadtune {

// The terms of a tuning cost for one run (tune/cost_terms.hpp says how J combines them). Every
// term is a time average so that the weights are comparable across scenarios of any length T:
//   position_itae:  ∫ t |e| dt / (T²/2)   [m]     time-weighted mean position error
//   position_ise:   ∫ e² dt / T            [m²]
//   position_iae:   ∫ |e| dt / T           [m]
//   yaw_itae, yaw_ise, yaw_iae: the same of the wrapped yaw error [rad, rad²]
//   effort:         ∫ Σ (Vi − Vh)² dt / T  [V²]    (ideal rotors: of ωi − ωh, [rad²/s²])
//   saturation:     fraction of time any input is at 0 or its maximum [-]
//   max_tilt_deg:   peak angle between thrust axis and vertical [deg]
template <typename T>
struct CostTerms {
  T position_itae = T(0.0), position_ise = T(0.0), position_iae = T(0.0);
  T yaw_itae = T(0.0), yaw_ise = T(0.0), yaw_iae = T(0.0);
  T effort = T(0.0);
  double saturation = 0.0;  // a time fraction: piecewise constant in the gains (zero gradient)
  T max_tilt_deg = T(0.0);
};

template <typename T>
class MissionAccumulatorT {
 public:
  // hover_input and max_input are Vh and Vmax, or ωh and ωmax when the inputs are rotor speeds.
  MissionAccumulatorT(const Scenario& scenario, double hover_input, double hover_speed_rad_s,
                      double max_input, bool inputs_are_voltages, bool spec_metrics)
      : ref_(scenario.reference),
        hover_(hover_input),
        hover_speed_(hover_speed_rad_s),
        max_(max_input),
        spec_(spec_metrics && std::is_same_v<T, double>) {
    m_.inputs_are_voltages = inputs_are_voltages;
    if (ref_.attitude_mode) m_.axis_tracked = {false, false, true};
    if (spec_) add_steps(scenario);
  }

  // One sample at time t over the step dt. `allocation_limited`: the mixer had to cut a demand.
  void add(double t, const QuadState<T>& x, const QuadInput<T>& u, bool allocation_limited,
           double dt) {
    using std::sqrt;
    const T e3[3] = {x[idx::x] - ref_.x.value(t), x[idx::y] - ref_.y.value(t),
                     x[idx::z] - ref_.z.value(t)};
    T sq(0.0);
    if (!ref_.attitude_mode) sq += e3[0] * e3[0] + e3[1] * e3[1];
    sq += e3[2] * e3[2];
    // |e| with a zero-safe derivative (sqrt'(0) is infinite).
    const T e = value_of(sq) > 0.0 ? sqrt(sq) : T(0.0);
    last_error_ = e;
    last_error_m_ = value_of(e);
    max_error_m_ = std::max(max_error_m_, last_error_m_);
    c_.position_ise += sq * dt;
    c_.position_iae += e * dt;
    c_.position_itae += e * (t * dt);
    const T ey = wrap_angle(x[idx::psi] - ref_.psi.value(t));
    const T ay = abs_value(ey);
    max_yaw_error_ = std::max(max_yaw_error_, value_of(ay));
    c_.yaw_ise += ey * ey * dt;
    c_.yaw_iae += ay * dt;
    c_.yaw_itae += ay * (t * dt);
    bool saturated = false;
    for (int i = 0; i < 4; ++i) {
      const T dv = u[i] - hover_;
      c_.effort += dv * dv * dt;
      saturated = saturated || value_of(u[i]) <= 0.0 || value_of(u[i]) >= max_;
    }
    if (saturated) saturated_s_ += dt;
    // Tilt of the thrust axis from vertical is acos(cφ cθ): track the smallest cosine, take acos
    // when read. tilt <= |φ| + |θ|, so the cosines are only needed when that bound beats the
    // record.
    const double bound = std::abs(value_of(x[idx::phi])) + std::abs(value_of(x[idx::theta]));
    if (bound > max_tilt_bound_) {
      using std::cos;
      const T cos_tilt = cos(x[idx::phi]) * cos(x[idx::theta]);
      const double c = value_of(cos_tilt);
      if (c < min_cos_) {
        min_cos_ = c;
        min_cos_tilt_ = cos_tilt;
        max_tilt_bound_ = std::acos(std::clamp(c, -1.0, 1.0));
      }
    }
    duration_s_ += dt;
    if constexpr (std::is_same_v<T, double>)
      if (spec_) add_spec(t, x, e3, allocation_limited, dt);
  }

  // Position error [m] of the last sample (for the failure bound), and as T.
  double last_position_error_m() const { return last_error_m_; }
  const T& last_position_error() const { return last_error_; }

  // The cost terms so far (time averages).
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

  // The SPEC §6 metrics so far (real parts); axes and steps only with spec_metrics.
  QuadrotorMetrics metrics() const {
    QuadrotorMetrics m = m_;
    m.position = {value_of(c_.position_ise), value_of(c_.position_iae), value_of(c_.position_itae),
                  max_error_m_, duration_s_};
    m.yaw = {value_of(c_.yaw_ise), value_of(c_.yaw_iae), value_of(c_.yaw_itae), max_yaw_error_,
             duration_s_};
    m.final_position_error_m = last_error_m_;
    m.effort_voltage = value_of(c_.effort);
    m.saturated_time_s = saturated_s_;
    m.max_tilt_rad = std::acos(std::clamp(min_cos_, -1.0, 1.0));
    m.duration_s = duration_s_;
    return m;
  }

 private:
  void add_steps(const Scenario& scenario) {
    const Signal* signals[4] = {&ref_.x, &ref_.y, &ref_.z, &ref_.psi};
    const char* names[4] = {"x", "y", "z", "psi"};
    for (int a = 0; a < 4; ++a) {
      if (a < 3 && !m_.axis_tracked[a]) continue;
      std::vector<StepEvent> events = signals[a]->steps(scenario.duration_s);
      for (size_t k = 0; k < events.size(); ++k) {
        StepMetrics s;
        s.axis = names[a];
        s.time_s = events[k].time_s;
        s.from = events[k].from;
        s.to = events[k].to;
        s.segment_end_s = k + 1 < events.size() ? events[k + 1].time_s : scenario.duration_s;
        m_.steps.push_back(s);
        axis_steps_[a].push_back(m_.steps.size() - 1);
      }
    }
  }

  void add_spec(double t, const QuadState<double>& x, const double* e, bool allocation_limited,
                double dt) {
    for (int a = 0; a < 3; ++a)
      if (m_.axis_tracked[a]) m_.axis[a].add(t, e[a], dt);
    // Only the step whose segment contains t can take the sample; steps of an axis are in order.
    for (int a = 0; a < 4; ++a) {
      size_t& k = cursor_[a];
      const std::vector<size_t>& list = axis_steps_[a];
      while (k < list.size() && t >= m_.steps[list[k]].segment_end_s) ++k;
      if (k < list.size()) m_.steps[list[k]].add(t, x[a == 3 ? idx::psi : idx::x + a], dt);
    }
    for (int i = 0; i < 4; ++i) {
      const double dw = x[idx::w1 + i] - hover_speed_;
      m_.effort_speed += dw * dw * dt;
    }
    if (allocation_limited) m_.allocation_limited_time_s += dt;
  }

  const QuadReference& ref_;
  double hover_, hover_speed_, max_;
  bool spec_;
  CostTerms<T> c_;  // raw integrals until terms() averages them
  double saturated_s_ = 0.0, duration_s_ = 0.0;
  double last_error_m_ = 0.0, max_error_m_ = 0.0, max_yaw_error_ = 0.0;
  double min_cos_ = 1.0, max_tilt_bound_ = 0.0;
  T min_cos_tilt_ = T(1.0);
  T last_error_ = T(0.0);
  QuadrotorMetrics m_;                             // the spec-only parts
  std::array<std::vector<size_t>, 4> axis_steps_;  // per axis x y z ψ: indices into m_.steps
  std::array<size_t, 4> cursor_{0, 0, 0, 0};       // per axis: the step being measured
};

}  // namespace quadtune
