#include "quadtune/control/mrac.hpp"

#include <cmath>

namespace quadtune {

NamedGains Mrac::default_gains() {
  return NamedGains({{"gamma", 2.0, 0.0, 100.0, "1/s"}});  // SPEC §4.4: γ = 2
}

Mrac::Mrac(const Signal& reference, const NamedGains& gains, MracOptions options)
    : r_(reference), gamma_(gains.get("gamma")), opt_(options) {}

void Mrac::reset(double, const ScalarState&) {
  ym_ = 0.0;  // zero initial states and estimates (SPEC §4.4)
  kr_ = 0.0;
  ky_ = 0.0;
}

ScalarState Mrac::update(double t, const ScalarState& y, double dt) {
  const double r = r_.at(t).value;
  const double e = y[0] - ym_;
  const double u = kr_ * r + ky_ * y[0];
  kr_ += -dt * gamma_ * opt_.sign_b * e * r;
  ky_ += -dt * gamma_ * opt_.sign_b * e * y[0];
  // Reference model over the next period with r held: exact for a first-order system.
  const double decay = std::exp(-opt_.am * dt);
  ym_ = decay * ym_ + (1.0 - decay) * (opt_.bm / opt_.am) * r;
  return ScalarState(u);
}

const std::vector<std::string>& Mrac::estimate_names() const {
  static const std::vector<std::string> names = {"k_r", "k_y"};
  return names;
}

}  // namespace quadtune
