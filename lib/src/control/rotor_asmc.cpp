#include "quadtune/control/rotor_asmc.hpp"

#include <algorithm>
#include <cmath>

namespace quadtune {

NamedGains RotorAsmc::default_gains() {
  // kD sets the sliding-variable time constant h/kD ≈ 3.6e-3/0.05 = 0.071 s; η = 0.2 V of
  // switching; Φ = 2 rad/s boundary layer. γ per parameter: 1 / f², f ≈ (100, 1, 200, 4e4), so
  // every normalised parameter adapts at the same rate (10x faster than 0.1/f² halves the RMS error
  // on rotor-asmc; 100x starts to excite the switching).
  return NamedGains({{"k_d", 0.05, 0.0, 10.0, "V s/rad"},
                     {"eta", 0.2, 0.0, 5.0, "V"},
                     {"boundary_layer", 2.0, 0.0, 100.0, "rad/s"},
                     {"gamma.h", 1e-4, 0.0, 1e-2, ""},
                     {"gamma.a0", 1.0, 0.0, 100.0, ""},
                     {"gamma.a1", 2.5e-5, 0.0, 1e-2, ""},
                     {"gamma.a2", 6e-10, 0.0, 1e-6, ""}});
}

RotorAsmc::RotorAsmc(const Signal& reference, const NamedGains& gains, RotorAsmcOptions options)
    : r_(reference),
      kd_(gains.get("k_d")),
      eta_(gains.get("eta")),
      phi_(gains.get("boundary_layer")),
      gamma_{gains.get("gamma.h"), gains.get("gamma.a0"), gains.get("gamma.a1"),
             gains.get("gamma.a2")},
      opt_(options) {}

void RotorAsmc::reset(double t0, const ScalarState&) {
  const MotorParams& m = opt_.nominal;
  const double f = opt_.initial_fraction;
  h_ = f / m.b;
  a_ = {f * m.beta0 / m.b, f * m.beta1 / m.b, f * m.beta2 / m.b};
  wd_ = r_.at(t0).value;
}

ScalarState RotorAsmc::update(double t, const ScalarState& w_state, double dt) {
  const SignalSample ref = r_.at(t);
  wd_ = ref.value;
  const double w = w_state[0];
  const double s = w - ref.value;
  const double switching =
      phi_ > 0.0 ? std::clamp(s / phi_, -1.0, 1.0) : (s > 0.0 ? 1.0 : (s < 0.0 ? -1.0 : 0.0));
  const double f[3] = {1.0, w, w * w};
  const double v =
      h_ * ref.rate - kd_ * s - eta_ * switching + a_[0] * f[0] + a_[1] * f[1] + a_[2] * f[2];
  // Adaptation (Slotine & Li 8.7): ĥ̇ = −γ s ω̇d, â̇i = −γ s fi.
  h_ += -dt * gamma_[0] * s * ref.rate;
  for (int i = 0; i < 3; ++i) a_[i] += -dt * gamma_[1 + i] * s * f[i];
  return ScalarState(std::clamp(v, 0.0, opt_.nominal.max_voltage));
}

const std::vector<std::string>& RotorAsmc::estimate_names() const {
  static const std::vector<std::string> names = {"h", "a0", "a1", "a2"};
  return names;
}

}  // namespace quadtune
