// The one accumulator of a quadrotor mission, for any scalar: the tuner's cost terms
// (in T, so a Jet run yields exact gradients of J) and the SPEC §6 metrics quadtune-sim reports
// come from the same sums, sampled on the simulation grid (left rectangle rule).
//
// Always: Euclidean position and wrapped yaw error integrals (ISE, IAE, ITAE), input effort,
// saturated time, peak tilt. With `spec_metrics` (double only): per-axis integrals, the step
// metrics of every step of a piecewise reference, rotor-speed effort, allocation-limited time.
//
// For an ensemble T (lanes.hpp) every sum, record and duration is per lane, and stop_lanes()
// freezes the lanes whose flight failed (a failed lane stops counting; the others go on).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <type_traits>
#include <vector>

#include <Eigen/Core>

#include "quadtune/metrics/quadrotor_metrics.hpp"
#include "quadtune/metrics/step_lanes.hpp"
#include "quadtune/metrics/step_schedule.hpp"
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
//   command_jitter: Σ_k Σ_i ((u_i[k] − u_i[k−1]) / u_max)² / T  [1/s] over the samples k, what
//                   sensor noise costs a vehicle in motor wear, heat and current: the power of
//                   the commands' first difference, a high-pass. Counted with noise on only.
template <typename T>
struct CostTerms {
  T position_itae = T(0.0), position_ise = T(0.0), position_iae = T(0.0);
  T yaw_itae = T(0.0), yaw_ise = T(0.0), yaw_iae = T(0.0);
  T effort = T(0.0);
  PrimalOf<T> saturation = 0.0;  // a time fraction: piecewise constant in the gains (no gradient)
  T max_tilt_deg = T(0.0);
  T command_jitter = T(0.0);
};

// The cost terms of lane `lane` of an ensemble's terms (of a double or Jet run: the real parts).
template <typename T>
CostTerms<double> lane_terms(const CostTerms<T>& c, int lane) {
  CostTerms<double> out;
  out.position_itae = lane_value(c.position_itae, lane);
  out.position_ise = lane_value(c.position_ise, lane);
  out.position_iae = lane_value(c.position_iae, lane);
  out.yaw_itae = lane_value(c.yaw_itae, lane);
  out.yaw_ise = lane_value(c.yaw_ise, lane);
  out.yaw_iae = lane_value(c.yaw_iae, lane);
  out.effort = lane_value(c.effort, lane);
  out.saturation = lane_value(c.saturation, lane);
  out.max_tilt_deg = lane_value(c.max_tilt_deg, lane);
  out.command_jitter = lane_value(c.command_jitter, lane);
  return out;
}

template <typename T>
class MissionAccumulatorT {
  using R = PrimalOf<T>;  // double, or the ensemble's lanes
  using M = MaskOf<T>;    // bool, or a lane mask

 public:
  // hover_input and max_input are Vh and Vmax, or ωh and ωmax when the inputs are rotor speeds
  // (an ensemble: each lane's plant's).
  MissionAccumulatorT(const Scenario& scenario, R hover_input, R hover_speed_rad_s, R max_input,
                      bool inputs_are_voltages, bool spec_metrics)
      : ref_(scenario.reference),
        hover_(hover_input),
        hover_speed_(hover_speed_rad_s),
        max_(max_input),
        spec_(spec_metrics && std::is_same_v<T, double>) {
    m_.inputs_are_voltages = inputs_are_voltages;
    if (ref_.attitude_mode) m_.axis_tracked = {false, false, true};
    if constexpr (std::is_same_v<T, double>)
      if (spec_) add_steps(scenario);
  }

  // One sample at time t over the step dt, given the references at t (sample_references: the
  // law's) and the attitude's trigonometry at x (QuadrotorPlantT::attitude_trig, which the flight
  // shares). `allocation_limited`: the mixer had to cut a demand.
  void add(double t, const QuadState<T>& x, const QuadInput<T>& u, M allocation_limited, double dt,
           const EulerTrig<T>& trig, const QuadReferenceSample& r) {
    using std::acos;
    using std::max;
    const T e3[3] = {x[idx::x] - r.x.value, x[idx::y] - r.y.value, x[idx::z] - r.z.value};
    T sq(0.0);
    if (!ref_.attitude_mode) sq += e3[0] * e3[0] + e3[1] * e3[1];
    sq += e3[2] * e3[2];
    // |e| with a zero-safe derivative (sqrt'(0) is infinite).
    const T e = sqrt_of_positive(sq);
    keep(last_error_, e);
    keep(last_error_m_, primal(e));
    max_error_m_ = max(max_error_m_, last_error_m_);
    add_to(c_.position_ise, T(sq * dt));
    add_to(c_.position_iae, T(e * dt));
    add_to(c_.position_itae, T(e * (t * dt)));
    const T ey = wrap_angle(T(x[idx::psi] - r.psi.value));
    const T ay = abs_value(ey);
    R ay_record = max_yaw_error_;  // a failed lane keeps its record
    keep(ay_record, primal(ay));
    max_yaw_error_ = max(max_yaw_error_, ay_record);
    add_to(c_.yaw_ise, T(ey * ey * dt));
    add_to(c_.yaw_iae, T(ay * dt));
    add_to(c_.yaw_itae, T(ay * (t * dt)));
    M saturated{};
    if constexpr (std::is_same_v<T, double>) {
      // The four squares at once, summed in rotor order as below (the same bits).
      const Eigen::Array4d dv = u.array() - hover_, inc = dv * dv * dt;
      for (int i = 0; i < 4; ++i) c_.effort += inc[i];
    } else {
      for (int i = 0; i < 4; ++i) {
        const T dv = u[i] - hover_;
        add_to(c_.effort, T(dv * dv * dt));
      }
    }
    if (jitter_) [[unlikely]]
      add_jitter(u);
    for (int i = 0; i < 4; ++i)
      saturated = saturated || primal(u[i]) <= 0.0 || primal(u[i]) >= max_;
    add_time_when(saturated_s_, saturated, dt);
    // Tilt of the thrust axis from vertical is acos(cφ cθ): track the smallest cosine, take acos
    // when read. A double takes every sample's from the shared trigonometry (one product); a Jet
    // or an ensemble, whose product costs more, only when |φ| + |θ| (>= tilt) beats the record.
    if constexpr (std::is_same_v<T, double>) {
      const double c = trig.cphi * trig.cth;
      if (c < min_cos_) min_cos_ = min_cos_tilt_ = c;
    } else {
      const R bound = abs_value(primal(x[idx::phi])) + abs_value(primal(x[idx::theta]));
      const M record = active_ && bound > max_tilt_bound_;
      if (any_lane(record)) {
        const T cos_tilt = trig.cphi * trig.cth;
        const R c = primal(cos_tilt);
        const M lower = record && c < min_cos_;
        if (any_lane(lower)) {
          min_cos_ = select(lower, c, min_cos_);
          min_cos_tilt_ = select(lower, cos_tilt, min_cos_tilt_);
          max_tilt_bound_ = select(lower, R(acos(clamp_value(c, -1.0, 1.0))), max_tilt_bound_);
        }
      }
    }
    add_to(duration_s_, R(dt));
    if constexpr (std::is_same_v<T, double>)
      if (spec_) add_spec(t, x, e3, allocation_limited, dt);
  }

  // Counts command_jitter from the next sample on (a flight with sensor noise).
  void track_command_jitter() { jitter_ = true; }

  // Position error [m] of the last sample (for the failure bound), and as T.
  const R& last_position_error_m() const { return last_error_m_; }
  const T& last_position_error() const { return last_error_; }

  // An ensemble's lanes in `failed` stop counting from now on (their sums, records and duration
  // keep the values of their last sample). A scalar run simply ends at its failure.
  void stop_lanes(const M& failed) { active_ = active_ && !failed; }

  // The cost terms so far (time averages).
  CostTerms<T> terms() const {
    using std::acos;
    CostTerms<T> c = c_;
    const R D = select(duration_s_ > 0.0, duration_s_, R(1.0));
    const T half_sq(0.5 * D * D);
    c.position_itae /= half_sq;
    c.yaw_itae /= half_sq;
    for (T* v :
         {&c.position_ise, &c.position_iae, &c.yaw_ise, &c.yaw_iae, &c.effort, &c.command_jitter})
      *v /= T(D);
    c.saturation = saturated_s_ / D;
    // acos' is infinite at 1: a run that never tilts has tilt 0 and no gradient.
    const M tilted = min_cos_ < 1.0;
    if (any_lane(tilted))
      c.max_tilt_deg = select(tilted, T(acos(min_cos_tilt_) * T(180.0 / std::numbers::pi)), T(0.0));
    else
      c.max_tilt_deg = T(0.0);
    return c;
  }

  // The SPEC §6 metrics so far (real parts; of lane `lane` for an ensemble); axes and steps
  // only with spec_metrics.
  QuadrotorMetrics metrics(int lane = 0) const {
    QuadrotorMetrics m = m_;
    const double duration = lane_value(duration_s_, lane);
    m.position = {lane_value(c_.position_ise, lane), lane_value(c_.position_iae, lane),
                  lane_value(c_.position_itae, lane), lane_value(max_error_m_, lane), duration};
    m.yaw = {lane_value(c_.yaw_ise, lane), lane_value(c_.yaw_iae, lane),
             lane_value(c_.yaw_itae, lane), lane_value(max_yaw_error_, lane), duration};
    m.final_position_error_m = lane_value(last_error_m_, lane);
    m.effort_voltage = lane_value(c_.effort, lane);
    m.saturated_time_s = lane_value(saturated_s_, lane);
    m.max_tilt_rad = std::acos(std::clamp(lane_value(min_cos_, lane), -1.0, 1.0));
    m.duration_s = duration;
    if constexpr (std::is_same_v<T, double>)
      if (spec_) step_lanes_.write(m.steps);  // the steps still measuring
    if (spec_)
      for (int a = 0; a < 3; ++a)
        if (m.axis_tracked[a])  // each axis took every sample, so its duration is the run's
          m.axis[a] = {axis_ise_[a], axis_iae_[a], axis_itae_[a], axis_max_abs_[a], duration};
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
        schedule_.add(a, m_.steps.size() - 1);
      }
    }
  }

  // Out of line: inlined into add(), it made the cost flight, which never calls it, take 1.3 M
  // more instructions.
  [[gnu::noinline]] void add_spec(double t, const QuadState<double>& x, const double* e,
                                  bool allocation_limited, double dt) {
    // ErrorIntegrals::add of the three axes at once, each operation as there (the same bits);
    // metrics() hands the tracked axes' sums out.
    const Eigen::Array4d ea(e[0], e[1], e[2], 0.0), abs_e = ea.abs();
    axis_ise_ += ea * ea * dt;
    axis_iae_ += abs_e * dt;
    axis_itae_ += t * abs_e * dt;
    axis_max_abs_ = axis_max_abs_.max(abs_e);  // std::max(max, |e|) in each lane
    // The steps measured (one an axis) in SIMD lanes (step_lanes.hpp): loaded and stored back
    // only where the set changes (docs/benchmarks.md has what this saves).
    if (schedule_.changes_at(t)) {
      step_lanes_.store(m_.steps);
      schedule_.select(t, m_.steps);
      for (const StepSchedule::Measured& s : schedule_.measured())
        step_lanes_.load(s.axis, s.step, m_.steps[s.step]);
    }
    step_lanes_.add(t, {x[idx::x], x[idx::y], x[idx::z], x[idx::psi]}, dt);
    // The four squares at once, summed in rotor order (the same bits as one at a time).
    const Eigen::Array4d dw = x.template segment<4>(idx::w1).array() - hover_speed_,
                         inc = dw * dw * dt;
    for (int i = 0; i < 4; ++i) m_.effort_speed += inc[i];
    if (allocation_limited) m_.allocation_limited_time_s += dt;
  }

  // Out of line: only a flight with sensor noise takes it.
  [[gnu::noinline]] void add_jitter(const QuadInput<T>& u) {
    if (!have_last_u_) {
      last_u_ = u;
      have_last_u_ = true;
      return;
    }
    T sum(0.0);
    for (int i = 0; i < 4; ++i) {
      const T du = (u[i] - last_u_[i]) / T(max_);
      sum += du * du;
    }
    add_to(c_.command_jitter, sum);
    last_u_ = u;
  }

  // sum += inc (an ensemble: in its active lanes only).
  template <typename S>
  void add_to(S& sum, const S& inc) const {
    if constexpr (std::is_same_v<M, bool>)
      sum += inc;
    else
      sum += keep_where(active_, inc);
  }
  // sum += dt where `when` holds (and the lane is active).
  void add_time_when(R& sum, const M& when, double dt) const {
    if constexpr (std::is_same_v<M, bool>) {
      if (when) sum += dt;
    } else {
      sum += keep_where(when && active_, R(dt));
    }
  }
  // v = latest (an ensemble: in its active lanes only).
  template <typename S>
  void keep(S& v, const S& latest) const {
    if constexpr (std::is_same_v<M, bool>)
      v = latest;
    else
      v = select(active_, latest, v);
  }

  const QuadReference& ref_;
  R hover_, hover_speed_, max_;
  bool spec_;
  M active_ = M(true);   // the lanes still flying (a scalar run: always)
  CostTerms<T> c_;       // raw integrals until terms() averages them
  bool jitter_ = false;  // count command_jitter
  bool have_last_u_ = false;
  QuadInput<T> last_u_;
  R saturated_s_ = 0.0, duration_s_ = 0.0;
  R last_error_m_ = 0.0, max_error_m_ = 0.0, max_yaw_error_ = 0.0;
  R min_cos_ = 1.0, max_tilt_bound_ = 0.0;
  T min_cos_tilt_ = T(1.0);
  T last_error_ = T(0.0);
  QuadrotorMetrics m_;  // the spec-only parts
  // The spec-only per-axis integrals of the x, y, z errors (lane 3 unused), for ErrorIntegrals.
  Eigen::Array4d axis_ise_ = Eigen::Array4d::Zero(), axis_iae_ = Eigen::Array4d::Zero(),
                 axis_itae_ = Eigen::Array4d::Zero(), axis_max_abs_ = Eigen::Array4d::Zero();
  // The steps that take each sample: a double run's (the only one with spec metrics); nothing in
  // the other scalars' accumulators.
  struct NoSchedule {};
  [[no_unique_address]] std::conditional_t<std::is_same_v<T, double>, StepSchedule, NoSchedule>
      schedule_;
  [[no_unique_address]] std::conditional_t<std::is_same_v<T, double>, StepLanes, NoSchedule>
      step_lanes_;
};

}  // namespace quadtune
