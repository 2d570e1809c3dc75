// Model reference adaptive control of a first-order plant (SPEC §4.4, thesis 1.1–1.5; the
// Slotine & Li example 8.1):
//   plant ẏ = a y + b u (a, b unknown, sgn b known),  reference model ẏm = −am ym + bm r,
//   u = k̂r r + k̂y y,   k̂̇r = −γ sgn(b) e r,   k̂̇y = −γ sgn(b) e y,   e = y − ym.
// Matching gives k̂r* = bm / b and k̂y* = −(am + a) / b: 4/3 and −5/3 for the thesis numbers.
// The reference model is discretised exactly for r held over a controller period; the
// estimates by forward Euler. Gains: gamma.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "quadtune/control/named_gains.hpp"
#include "quadtune/model/scalar_plants.hpp"
#include "quadtune/reference/signal.hpp"

namespace quadtune {

struct MracOptions {
  double am = 4.0;      // reference model pole [1/s]
  double bm = 4.0;      // reference model gain [1/s]
  double sign_b = 1.0;  // the one thing the designer knows about the plant
};

class Mrac {
 public:
  static NamedGains default_gains();
  Mrac(const Signal& reference, const NamedGains& gains, MracOptions options = {});

  void reset(double t0, const ScalarState& y0);
  ScalarState update(double t, const ScalarState& y, double dt);

  // The output the controller wants the plant to follow now: ym.
  double tracked_reference() const { return ym_; }
  double command_reference(double t) const { return r_.at(t).value; }
  const std::vector<std::string>& estimate_names() const;
  std::array<double, 2> estimate_values() const { return {kr_, ky_}; }
  std::array<double, 2> true_estimates(const FirstOrderPlant& p, double) const {
    return {opt_.bm / p.b, -(opt_.am + p.a) / p.b};
  }

 private:
  const Signal& r_;
  double gamma_;
  MracOptions opt_;
  double ym_ = 0.0, kr_ = 0.0, ky_ = 0.0;
};

}  // namespace quadtune
