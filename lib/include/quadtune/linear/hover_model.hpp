// Open-loop linear models of the quadrotor about hover, from exact (ceres::Jet) Jacobians of the
// nonlinear model — no finite differences (DESIGN principle 1):
//   16 states x y z vx vy vz φ θ ψ p q r ω1 … ω4, inputs V1 … V4 [V];
//   12 states (ideal rotors: ω follows its command at once), inputs ω1 … ω4 [rad/s].
//
//   HoverPoint at{0, 0, 5, 0.3};                       // position [m] and yaw [rad]
//   OpenLoopModel m = open_loop_model(QuadrotorPlant::nominal(thesis_vehicle()), at);
//   double g = m.sys.A(idx::vx, idx::theta);            // ∂ẍ/∂θ = g at ψ = 0
#pragma once

#include "quadtune/linear/state_space.hpp"
#include "quadtune/model/quadrotor.hpp"
#include "quadtune/model/trim.hpp"
#include "quadtune/reference/scenario.hpp"

namespace quadtune {

struct HoverPoint {
  double x = 0.0, y = 0.0, z = 0.0;  // [m]
  double psi = 0.0;                  // [rad]
};

// The reference that holds the vehicle at `at`: what the controllers track when linearized.
QuadReference hover_reference(const HoverPoint& at);

struct OpenLoopModel {
  HoverTrim trim;
  StateSpace sys;
  double equilibrium_residual = 0.0;  // max |ẋ| at the trim: 0 up to rounding
};

// The plant's mass at t = 0 is the trim mass; `ideal_rotors` selects the 12-state model.
OpenLoopModel open_loop_model(const QuadrotorPlant& plant, const HoverPoint& at,
                              bool ideal_rotors = false);

}  // namespace quadtune
