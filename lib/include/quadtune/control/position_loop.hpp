// The outer loop that backstepping and adaptive backstepping share (SPEC §4.2): x and y
// backstepping channels give commanded accelerations, the thrust direction
//   ux = m (ẍcmd − a9 ẋ) / U1,   uy = m (ÿcmd − a10 ẏ) / U1,
// becomes desired roll and pitch by (3.5) under the tilt limit, and a critically damped command
// filter supplies the φ̇d, φ̈d the attitude laws need. In attitude mode (thesis 4.37) the
// user's φd, θd pass through instead. Written for any scalar T (gains, state and filter).
#pragma once

#include <array>

#include "quadtune/control/attitude_command.hpp"
#include "quadtune/control/reference_shaper.hpp"
#include "quadtune/control/synthesis_model.hpp"

namespace quadtune {

template <typename T>
struct AttitudeSetpointT {
  SignalSampleT<T> phi, theta;  // [rad], with rates and accelerations
};

template <typename T>
class PositionLoopT {
 public:
  // Gains (kA, kB) of x and y; filter bandwidth [rad/s]; tilt limit [rad].
  PositionLoopT(const T& ka_x, const T& kb_x, const T& ka_y, const T& kb_y, double filter_rad_s,
                double max_tilt_rad)
      : ka_x_(ka_x),
        kb_x_(kb_x),
        ka_y_(ka_y),
        kb_y_(kb_y),
        sin_max_tilt_(std::sin(max_tilt_rad)),
        phi_(filter_rad_s),
        theta_(filter_rad_s) {}

  void reset() {
    phi_.reset(T(0.0));
    theta_.reset(T(0.0));
  }

  // Set-points for synthesis state X, shaped reference r, believed mass [kg], the thrust U1 [N]
  // the altitude law asks for, and the controller period dt [s].
  // `tap(ux, uy)` may replace the thrust direction (a loop broken at ux, uy for margins).
  template <typename Tap>
  AttitudeSetpointT<T> update(const SynthesisStateT<T>& X, const SmoothReference& r,
                              bool attitude_mode, const SynthesisModel& model, const T& mass,
                              const T& U1, double dt, Tap&& tap) {
    driven_ = !attitude_mode;
    if (attitude_mode) return {sample_as<T>(r.phi), sample_as<T>(r.theta)};
    const T thrust = select(U1 < T(1e-3), T(1e-3), U1);
    const BackstepResult<T> bx =
        backstep(X[6] - r.x.value, X[7] - r.x.rate, T(r.x.accel), ka_x_, kb_x_);
    const BackstepResult<T> by =
        backstep(X[8] - r.y.value, X[9] - r.y.rate, T(r.y.accel), ka_y_, kb_y_);
    const T mass_per_thrust = mass / thrust;  // one division for both axes
    T ux = (bx.acceleration - model.a9 * X[7]) * mass_per_thrust;
    T uy = (by.acceleration - model.a10 * X[9]) * mass_per_thrust;
    tap(ux, uy);
    heading_.at(r.psi.value);
    tilt_ = attitude_from_thrust_direction(ux, uy, heading_, sin_max_tilt_);
    return {phi_.step(tilt_.phi_rad, dt), theta_.step(tilt_.theta_rad, dt)};
  }

  // The command filters' states (φd, φ̇d, θd, θ̇d), for linearization.
  std::array<T, 4> filter_state() const {
    return {phi_.value(), phi_.rate(), theta_.value(), theta_.rate()};
  }
  void set_filter_state(const std::array<T, 4>& s) {
    phi_.set_state(s[0], s[1]);
    theta_.set_state(s[2], s[3]);
  }
  // The filters' continuous-time state derivative, in filter_state() order, driven by the tilt
  // command of the last update (call update with dt = 0 to evaluate at the current state);
  // zero in attitude mode, where the filters are not driven.
  std::array<T, 4> filter_rate() const {
    if (!driven_) return {T(0.0), T(0.0), T(0.0), T(0.0)};
    const std::array<T, 2> a = phi_.state_rate(tilt_.phi_rad);
    const std::array<T, 2> b = theta_.state_rate(tilt_.theta_rad);
    return {a[0], a[1], b[0], b[1]};
  }

 private:
  T ka_x_, kb_x_, ka_y_, kb_y_;
  double sin_max_tilt_;
  ReferencePrefilterT<T> phi_, theta_;
  TiltCommandT<T> tilt_;  // the unfiltered set-points of the last update
  HeadingTrig heading_;   // sin and cos of the shaped heading ψd
  bool driven_ = false;   // the last update was in position mode
};
using PositionLoop = PositionLoopT<double>;
using AttitudeSetpoint = AttitudeSetpointT<double>;

}  // namespace quadtune
