// The two single-state plants of the thesis's adaptive examples, flown by the same closed loop
// (sim/closed_loop.hpp) as the quadrotor.
//
//   FirstOrderPlant   ẏ = a y + b u                       (MRAC example, thesis 1.1–1.5)
//   RotorPlant        ω̇ = b V − β0 − β1 ω − β2 ω²,  0 <= V <= Vmax   (thesis 2.37, 4.1–4.10)
#pragma once

#include <Eigen/Core>
#include <algorithm>

#include "quadtune/model/rotor.hpp"

namespace quadtune {

using ScalarState = Eigen::Matrix<double, 1, 1>;

struct FirstOrderPlant {
  double a = 1.0;  // [1/s] unstable pole of the thesis example
  double b = 3.0;  // input gain

  ScalarState derivative(double, const ScalarState& y, const ScalarState& u) const {
    return ScalarState(a * y[0] + b * u[0]);
  }
  void apply_input(ScalarState&, const ScalarState&) const {}
};

struct RotorPlant {
  MotorParams motor;

  // The voltage is clamped to [0, Vmax] by the plant (the motor driver cannot do more).
  ScalarState derivative(double, const ScalarState& w, const ScalarState& v) const {
    const double volts = std::clamp(v[0], 0.0, motor.max_voltage);
    return ScalarState(rotor_acceleration(motor, std::max(w[0], 0.0), volts));
  }
  void apply_input(ScalarState&, const ScalarState&) const {}
};

}  // namespace quadtune
