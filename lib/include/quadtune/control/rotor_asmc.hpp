// Adaptive sliding-mode control of the rotor speed (SPEC §4.5, thesis 4.1–4.10; Slotine & Li
// §8.7). The motor (2.37) is written V = h ω̇ + a0 + a1 ω + a2 ω² with h = 1/b, ai = βi/b, and
//   s = ω − ωd,  V = ĥ ω̇d − kD s − η sat(s/Φ) + â0 + â1 ω + â2 ω²,
//   ĥ̇ = −γh s ω̇d,  â̇i = −γi s fi,  f = (1, ω, ω²).
// Φ = 0 is the thesis's sign(s) (and its chattering); Φ > 0 a boundary layer. The SPEC's single
// γ becomes one per parameter, scaled by the regressor magnitudes (ω ≈ 200 rad/s makes ω² four
// orders above ω), which is the same law with normalised regressors.
// Gains: k_d, eta, boundary_layer, gamma.h, gamma.a0, gamma.a1, gamma.a2.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "quadtune/control/named_gains.hpp"
#include "quadtune/model/scalar_plants.hpp"
#include "quadtune/reference/signal.hpp"

namespace quadtune {

struct RotorAsmcOptions {
  // Initial estimates as a fraction of the table values (0: the controller knows nothing).
  double initial_fraction = 0.5;
  MotorParams nominal;  // the table values the initial estimates are drawn from
};

class RotorAsmc {
 public:
  static NamedGains default_gains();
  RotorAsmc(const Signal& reference, const NamedGains& gains, RotorAsmcOptions options = {});

  void reset(double t0, const ScalarState& w0);
  ScalarState update(double t, const ScalarState& w, double dt);

  double tracked_reference() const { return wd_; }
  double command_reference(double t) const { return r_.at(t).value; }
  const std::vector<std::string>& estimate_names() const;
  std::array<double, 4> estimate_values() const { return {h_, a_[0], a_[1], a_[2]}; }
  std::array<double, 4> true_estimates(const RotorPlant& p, double) const {
    const MotorParams& m = p.motor;
    return {1.0 / m.b, m.beta0 / m.b, m.beta1 / m.b, m.beta2 / m.b};
  }

 private:
  const Signal& r_;
  double kd_, eta_, phi_;
  std::array<double, 4> gamma_;  // h, a0, a1, a2
  RotorAsmcOptions opt_;
  double wd_ = 0.0, h_ = 0.0;
  std::array<double, 3> a_{};
};

}  // namespace quadtune
