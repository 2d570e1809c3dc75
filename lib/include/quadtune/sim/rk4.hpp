// Classical fourth-order Runge–Kutta step for a plant with a held input (zero-order hold).
#pragma once

#include <type_traits>

#include "quadtune/sim/held_input.hpp"
#include "quadtune/simd/finite_state.hpp"
#include "quadtune/simd/flatten.hpp"

namespace quadtune {

// x advanced by one classical fourth-order Runge–Kutta step of dx/dt = plant.derivative(t, x, u)
// from t to t + dt with u held (zero-order hold), in place: x += dt/6 (k1 + 2 k2 + 2 k3 + k4).
// `at_x`: what the caller already computed from x for the plant (the first stage's
// plant.derivative(t, x, u, at_x...); closed_loop.hpp), none by default; in place rather than
// into a new state copied back.
// Returns all_finite of the new x (finite_state.hpp) for a double state, else true: the caller
// tests a Jet state and an ensemble's observer its lanes.
template <typename Plant, typename State, typename Input, typename... AtX>
QUADTUNE_FLATTEN bool rk4_advance(const Plant& plant, double t, State& x, const Input& u, double dt,
                                  const AtX&... at_x) {
  // The held input as a local the stages share, and what the plant computes from it once (the
  // caller's u may alias memory a call in a stage (sincos) could write: a stage would reload it).
  const auto held = held_input(plant, u);
  const State k1 = plant.derivative(t, x, held, at_x...);
  if constexpr (sizeof...(AtX) == 1 && requires { plant.stage_trig(at_x..., x, k1, dt); }) {
    // A plant that shares its trigonometry at x steps it to each stage: the quadrotor's attitude
    // lies h η̇ from x's, and angle-addition series replace the stages' nine sincos
    // (QuadrotorPlantT::stage_trig; tests/kinematics_test.cpp holds it to the path below).
    // One stage state for the three stages: a new Jet state first builds its 16 Jets as zero.
    State stage = x + (0.5 * dt) * k1;
    const State k2 =
        plant.derivative(t + 0.5 * dt, stage, held, plant.stage_trig(at_x..., stage, k1, 0.5 * dt));
    stage = x + (0.5 * dt) * k2;
    const State k3 =
        plant.derivative(t + 0.5 * dt, stage, held, plant.stage_trig(at_x..., stage, k2, 0.5 * dt));
    stage = x + dt * k3;
    const State k4 =
        plant.derivative(t + dt, stage, held, plant.stage_trig(at_x..., stage, k3, dt));
    if constexpr (std::is_same_v<typename State::Scalar, double>) {
      // A double state is formed in `stage` and tested there, in the registers it was summed
      // in, then written, rather than loaded back from x (finite_state.hpp).
      stage = x + (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
      x = stage;
      return all_finite(stage);
    } else {
      x += (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
  } else {
    const State k2 = plant.derivative(t + 0.5 * dt, State(x + (0.5 * dt) * k1), held);
    const State k3 = plant.derivative(t + 0.5 * dt, State(x + (0.5 * dt) * k2), held);
    const State k4 = plant.derivative(t + dt, State(x + dt * k3), held);
    x += (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  if constexpr (std::is_same_v<typename State::Scalar, double>)
    return all_finite(x);
  else
    return true;  // the caller tests a Jet state itself
}

// One RK4 step from x, as a new state: rk4_advance on a copy of x (the flights advance in
// place; this is for callers that keep x, such as the sampled linearization and the tests).
template <typename Plant, typename State, typename Input, typename... AtX>
QUADTUNE_FLATTEN State rk4_step(const Plant& plant, double t, const State& x, const Input& u,
                                double dt, const AtX&... at_x) {
  State next = x;
  (void)rk4_advance(plant, t, next, u, dt, at_x...);
  return next;
}

}  // namespace quadtune
