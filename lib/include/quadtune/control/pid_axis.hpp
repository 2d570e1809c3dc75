// One PID loop with derivative on the measured rate and clamping anti-windup (SPEC §4).
//
//   u = kp e + ki ∫e dt + kd ė,    ė = ṙ − ẏ (measured rate, never a differentiated position)
//
// Anti-windup by conditional integration: when the output would exceed [lower, upper] and the
// error pushes it further out, the integrator holds its value (PX4's rate controller does the
// same). Non-finite errors never enter the integrator. Written for any scalar T (double, or a
// ceres::Jet that carries derivatives with respect to the gains).
#pragma once

#include <cmath>

#include "quadtune/scalar.hpp"

namespace quadtune {

template <typename T>
struct PidGainsT {
  T kp{0.0};
  T ki{0.0};
  T kd{0.0};
};
using PidGains = PidGainsT<double>;

template <typename T>
class PidAxisT {
 public:
  PidAxisT() = default;
  PidAxisT(PidGainsT<T> g, double lower, double upper) : g_(g), lower_(lower), upper_(upper) {}

  void reset() { integral_ = T(0.0); }
  void set_gains(PidGainsT<T> g) { g_ = g; }

  // Output for error e and error rate e_rate over the controller period dt [s], clamped.
  T update(const T& e, const T& e_rate, double dt) {
    using std::isfinite;
    last_error_ = e;
    const T unsat = g_.kp * e + g_.kd * e_rate;
    // The integral runs even at ki = 0: its output share is then 0, and a Jet still gets the
    // derivative with respect to ki.
    // The anti-windup test needs only primal values (the same numbers for a double); an
    // ensemble decides it lane by lane.
    const T trial = integral_ + e * dt;
    const auto out = primal(unsat) + primal(g_.ki) * primal(trial);
    const auto push = primal(e) * primal(g_.ki);
    const auto pushes_out = (out > upper_ && push > 0.0) || (out < lower_ && push < 0.0);
    const auto integrate = isfinite(e) && !pushes_out;
    if constexpr (kIsEnsemble<T>) {
      // An ensemble selects the output, not the integral it is computed from: both candidates
      // are ready when the mask is, so the select is the only step the mask adds to the
      // output's dependency chain (a double branches, and a predicted branch adds none).
      const T held = unsat + g_.ki * integral_;
      integral_ = select(integrate, trial, integral_);
      return clamp_value(select(integrate, out, held), lower_, upper_);
    } else {
      assign_where(integral_, integrate, trial);
      return clamp_value(T(unsat + g_.ki * integral_), lower_, upper_);
    }
  }

  const T& integral() const { return integral_; }
  // Linearization: the integrator as a state, and the error it integrates (its derivative).
  void set_integral(const T& v) { integral_ = v; }
  const T& last_error() const { return last_error_; }

 private:
  PidGainsT<T> g_;
  // The output limits, as the primal type: an ensemble's broadcast once, not on every tick.
  PrimalOf<T> lower_ = -1e300, upper_ = 1e300;
  T integral_{0.0};
  T last_error_{0.0};
};
using PidAxis = PidAxisT<double>;

}  // namespace quadtune
