// The closed loop, generic over plant and controller: the controller runs every
// `controller_period_steps` integration steps and its output is held (zero-order hold); the
// plant is integrated by RK4 (or the adaptive oracle). An observer sees every sample and may
// declare a failure. Nothing here allocates.
//
// Plant:      State, Input; State derivative(double t, const State&, const Input&) const;
//             void apply_input(State&, const Input&) const;
// Controller: Input update(double t, const State&, double period_s);
// Observer:   FailureKind operator()(double t, const State&, const Input&, double dt);
//             called at every step start and once at the end with dt = 0.
//
// A plant with `attitude_trig(State)` (the quadrotor) shares what its derivative computes from
// the state first — the attitude's sines and cosines — with RK4's first stage and with a
// controller that takes it, update(t, state, period_s, trig): computed once a step, not two or
// three times (the same values, so the same results).
#pragma once

#include <cassert>
#include <cmath>
#include <stdexcept>
#include <tuple>
#include <type_traits>
#include <utility>

#include "quadtune/scalar.hpp"

#include "quadtune/sim/dormand_prince.hpp"
#include "quadtune/sim/options.hpp"
#include "quadtune/sim/rk4.hpp"

namespace quadtune {

// controller.update(t, x, dt, shared...) if the controller takes what the plant shares, else
// controller.update(t, x, dt).
template <typename Controller, typename State, typename... Shared>
auto controller_tick(Controller& controller, double t, const State& x, double dt,
                     const std::tuple<Shared...>& shared) {
  if constexpr (requires { controller.update(t, x, dt, std::declval<const Shared&>()...); })
    return std::apply([&](const auto&... s) { return controller.update(t, x, dt, s...); }, shared);
  else
    return controller.update(t, x, dt);
}

template <typename Plant, typename Controller, typename State, typename Observer>
RunStatus run_closed_loop(const Plant& plant, Controller& controller, State& x, double duration_s,
                          const SimulationOptions& opt, Observer&& observe) {
  using Input = decltype(controller.update(0.0, x, 0.0));
  // A scalar state (double, Jet) stops the run when it turns non-finite; an ensemble's observer
  // judges each lane itself (a diverged lane fails alone), and flies RK4 only.
  constexpr bool kScalarState = std::is_same_v<MaskOf<typename State::Scalar>, bool>;
  constexpr bool kSharedTrig = requires {
    plant.attitude_trig(x);
  };
  assert(opt.dt_s > 0.0 && opt.controller_period_steps >= 1 && duration_s >= 0.0);
  RunStatus status;
  const long n = std::lround(duration_s / opt.dt_s);
  const int period = opt.controller_period_steps;
  const double control_dt = period * opt.dt_s;
  AdaptiveOptions oracle;
  oracle.relative_tolerance = opt.oracle_relative_tolerance;
  oracle.absolute_tolerance = opt.oracle_relative_tolerance * 1e-1;
  Input u = controller.update(0.0, x, control_dt);
  plant.apply_input(x, u);
  int since_update = 0;  // steps since the last controller update (a counter: no division)
  for (long k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * opt.dt_s;
    // What the plant's derivative at x and the controller share (apply_input changes rotor
    // states only): the attitude's trigonometry, or nothing.
    const auto shared = [&] {
      if constexpr (kSharedTrig)
        return std::tuple(plant.attitude_trig(x));
      else
        return std::tuple<>();
    }();
    if (since_update == period) {
      u = controller_tick(controller, t, x, control_dt, shared);
      plant.apply_input(x, u);
      since_update = 0;
    }
    ++since_update;
    const FailureKind f = observe(t, x, u, opt.dt_s);
    if (f != FailureKind::kNone) {
      status = {true, f, t, k};
      return status;
    }
    if (opt.integrator == Integrator::kRk4) {
      x = std::apply([&](const auto&... s) { return rk4_step(plant, t, x, u, opt.dt_s, s...); },
                     shared);
    } else if constexpr (kScalarState) {
      dormand_prince(plant, t, t + opt.dt_s, x, u, oracle);
    } else {
      throw std::invalid_argument("run_closed_loop: an ensemble flies RK4 only");
    }
    if constexpr (kScalarState) {
      if (!x.allFinite()) {
        status = {true, FailureKind::kNonFinite, t + opt.dt_s, k + 1};
        return status;
      }
    }
  }
  status.steps = n;
  const FailureKind f = observe(static_cast<double>(n) * opt.dt_s, x, u, 0.0);
  if (f != FailureKind::kNone) status = {true, f, static_cast<double>(n) * opt.dt_s, n};
  return status;
}

}  // namespace quadtune
