// One PID loop with derivative on the measured rate and clamping anti-windup (SPEC §4).
//
//   u = kp e + ki ∫e dt + kd ė,    ė = ṙ − ẏ (measured rate, never a differentiated position)
//
// Anti-windup by conditional integration: when the output would exceed [lower, upper] and the
// error pushes it further out, the integrator holds its value (PX4's rate controller does the
// same). Non-finite errors never enter the integrator.
#pragma once

#include <cmath>

namespace quadtune {

struct PidGains {
  double kp = 0.0;
  double ki = 0.0;
  double kd = 0.0;
};

class PidAxis {
 public:
  PidAxis() = default;
  PidAxis(PidGains g, double lower, double upper) : g_(g), lower_(lower), upper_(upper) {}

  void reset() { integral_ = 0.0; }
  void set_gains(PidGains g) { g_ = g; }
  void set_limits(double lower, double upper) {
    lower_ = lower;
    upper_ = upper;
  }

  // Output for error e and error rate e_rate over the controller period dt [s], clamped.
  double update(double e, double e_rate, double dt) {
    const double unsat = g_.kp * e + g_.kd * e_rate;
    if (g_.ki != 0.0 && std::isfinite(e)) {
      const double trial = integral_ + e * dt;
      const double out = unsat + g_.ki * trial;
      const bool pushes_out =
          (out > upper_ && e * g_.ki > 0.0) || (out < lower_ && e * g_.ki < 0.0);
      if (!pushes_out) integral_ = trial;
    }
    const double u = unsat + g_.ki * integral_;
    return u < lower_ ? lower_ : (u > upper_ ? upper_ : u);
  }

  double integral() const { return integral_; }

 private:
  PidGains g_;
  double lower_ = -1e300, upper_ = 1e300;
  double integral_ = 0.0;
};

}  // namespace quadtune
