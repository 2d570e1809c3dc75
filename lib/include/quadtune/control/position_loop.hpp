// The outer loop that backstepping and adaptive backstepping share (SPEC §4.2): x and y
// backstepping channels give commanded accelerations, the thrust direction
//   ux = m (ẍcmd − a9 ẋ) / U1,   uy = m (ÿcmd − a10 ẏ) / U1,
// becomes desired roll and pitch by (3.5) under the tilt limit, and a critically damped command
// filter supplies the φ̇d, φ̈d the attitude laws need. In attitude mode (thesis 4.37) the
// user's φd, θd pass through instead.
#pragma once

#include <array>

#include "quadtune/control/attitude_command.hpp"
#include "quadtune/control/reference_shaper.hpp"
#include "quadtune/control/synthesis_model.hpp"

namespace quadtune {

struct AttitudeSetpoint {
  SignalSample phi, theta;  // [rad], with rates and accelerations
};

class PositionLoop {
 public:
  // Gains (kA, kB) of x and y; filter bandwidth [rad/s]; tilt limit [rad].
  PositionLoop(double ka_x, double kb_x, double ka_y, double kb_y, double filter_rad_s,
               double max_tilt_rad)
      : ka_x_(ka_x),
        kb_x_(kb_x),
        ka_y_(ka_y),
        kb_y_(kb_y),
        sin_max_tilt_(std::sin(max_tilt_rad)),
        phi_(filter_rad_s),
        theta_(filter_rad_s) {}

  void reset() {
    phi_.reset(0.0);
    theta_.reset(0.0);
  }

  // Set-points for synthesis state X, shaped reference r, believed mass [kg], the thrust U1 [N]
  // the altitude law asks for, and the controller period dt [s].
  // `tap(ux, uy)` may replace the thrust direction (a loop broken at ux, uy for margins).
  template <typename Tap>
  AttitudeSetpoint update(const SynthesisState& X, const SmoothReference& r, bool attitude_mode,
                          const SynthesisModel& model, double mass, double U1, double dt,
                          Tap&& tap) {
    if (attitude_mode) return {r.phi, r.theta};
    const double thrust = std::max(U1, 1e-3);
    const BackstepResult bx = backstep(X[6] - r.x.value, X[7] - r.x.rate, r.x.accel, ka_x_, kb_x_);
    const BackstepResult by = backstep(X[8] - r.y.value, X[9] - r.y.rate, r.y.accel, ka_y_, kb_y_);
    double ux = mass * (bx.acceleration - model.a9 * X[7]) / thrust;
    double uy = mass * (by.acceleration - model.a10 * X[9]) / thrust;
    tap(ux, uy);
    const TiltCommand tilt = attitude_from_thrust_direction(ux, uy, r.psi.value, sin_max_tilt_);
    return {phi_.step(tilt.phi_rad, dt), theta_.step(tilt.theta_rad, dt)};
  }

  // The command filters' states (φd, φ̇d, θd, θ̇d), for linearization.
  std::array<double, 4> filter_state() const {
    return {phi_.value(), phi_.rate(), theta_.value(), theta_.rate()};
  }
  void set_filter_state(const std::array<double, 4>& s) {
    phi_.set_state(s[0], s[1]);
    theta_.set_state(s[2], s[3]);
  }

 private:
  double ka_x_, kb_x_, ka_y_, kb_y_;
  double sin_max_tilt_;
  ReferencePrefilter phi_, theta_;
};

}  // namespace quadtune
