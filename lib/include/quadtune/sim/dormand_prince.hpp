// Adaptive Dormand–Prince 5(4) integrator (Dormand & Prince 1980; Hairer, Nørsett & Wanner,
// "Solving ODEs I", II.5) with a held input: the accuracy oracle the fixed-step RK4 is checked
// against. Not for the hot path.
#pragma once

#include <algorithm>
#include <cmath>

#include "quadtune/scalar.hpp"
#include "quadtune/sim/held_input.hpp"

namespace quadtune {

struct AdaptiveOptions {
  double relative_tolerance = 1e-11;
  double absolute_tolerance = 1e-12;
  double initial_step_s = 1e-4;
  double min_step_s = 1e-12;
  long max_steps = 50'000'000;
};

struct AdaptiveStats {
  long accepted = 0;
  long rejected = 0;
  bool ok = true;  // false when the step fell below min_step_s or max_steps was reached
};

// Integrate from t0 to t1 with u held; x is updated in place.
template <typename Plant, typename State, typename Input>
AdaptiveStats dormand_prince(const Plant& plant, double t0, double t1, State& x, const Input& u,
                             const AdaptiveOptions& opt = {}) {
  // Butcher tableau of DOPRI5.
  constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
  constexpr double a21 = 1.0 / 5;
  constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
  constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
  constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561,
                   a54 = -212.0 / 729;
  constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247, a64 = 49.0 / 176,
                   a65 = -5103.0 / 18656;
  constexpr double b1 = 35.0 / 384, b3 = 500.0 / 1113, b4 = 125.0 / 192, b5 = -2187.0 / 6784,
                   b6 = 11.0 / 84;
  // Error coefficients: 5th-order weights minus 4th-order weights.
  constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200,
                   e6 = 22.0 / 525, e7 = -1.0 / 40;
  // The held input as the seven stages see it, computed once (the quadrotor: its rotor drive).
  const auto held = held_input(plant, u);
  AdaptiveStats stats;
  double t = t0;
  double h = std::min(opt.initial_step_s, t1 - t0);
  State k1 = plant.derivative(t, x, held);
  while (t < t1) {
    if (stats.accepted + stats.rejected > opt.max_steps || h < opt.min_step_s) {
      stats.ok = false;
      return stats;
    }
    if (t + h > t1) h = t1 - t;
    const State k2 = plant.derivative(t + c2 * h, State(x + h * (a21 * k1)), held);
    const State k3 = plant.derivative(t + c3 * h, State(x + h * (a31 * k1 + a32 * k2)), held);
    const State k4 =
        plant.derivative(t + c4 * h, State(x + h * (a41 * k1 + a42 * k2 + a43 * k3)), held);
    const State k5 = plant.derivative(
        t + c5 * h, State(x + h * (a51 * k1 + a52 * k2 + a53 * k3 + a54 * k4)), held);
    const State k6 = plant.derivative(
        t + h, State(x + h * (a61 * k1 + a62 * k2 + a63 * k3 + a64 * k4 + a65 * k5)), held);
    const State x_new = x + h * (b1 * k1 + b3 * k3 + b4 * k4 + b5 * k5 + b6 * k6);
    const State k7 = plant.derivative(t + h, x_new, held);
    const State err = h * (e1 * k1 + e3 * k3 + e4 * k4 + e5 * k5 + e6 * k6 + e7 * k7);
    double norm = 0.0;  // RMS of the scaled error (Hairer's norm), on the values
    for (int i = 0; i < x.size(); ++i) {
      const double sc =
          opt.absolute_tolerance +
          opt.relative_tolerance * std::max(std::abs(value_of(x[i])), std::abs(value_of(x_new[i])));
      const double e = value_of(err[i]) / sc;
      norm += e * e;
    }
    norm = std::sqrt(norm / static_cast<double>(x.size()));
    if (norm <= 1.0) {
      t += h;
      x = x_new;
      k1 = k7;  // first-same-as-last
      ++stats.accepted;
    } else {
      ++stats.rejected;
    }
    const double factor = norm == 0.0 ? 5.0 : 0.9 * std::pow(norm, -0.2);
    h *= std::clamp(factor, 0.2, 5.0);
  }
  return stats;
}

}  // namespace quadtune
