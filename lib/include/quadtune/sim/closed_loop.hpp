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
// What a step shares, computed once and handed on (the same values, so the same results):
// - a plant with `attitude_trig(State)` (the quadrotor) shares what its derivative computes from
//   the state first — the attitude's sines and cosines — with RK4's first stage and the law;
// - the `references` argument, when given, samples what the law and the observer both read at
//   t (the quadrotor mission's references, sim/flight.hpp).
// A controller takes them as update(t, state, period_s, plant's..., references...), an observer
// as observe(t, state, input, dt, plant's..., references...) or observe(t, state, input, dt,
// references...), each if it has that overload.
#pragma once

#include <cassert>
#include <cmath>
#include <stdexcept>
#include <tuple>
#include <type_traits>
#include <utility>

#include <Eigen/Core>

#include "quadtune/scalar.hpp"

#include "quadtune/sim/dormand_prince.hpp"
#include "quadtune/sim/options.hpp"
#include "quadtune/sim/rk4.hpp"
#include "quadtune/simd/finite_state.hpp"

namespace quadtune {

// controller.update(t, x, dt, shared...) if the controller takes what the step shares, else
// controller.update(t, x, dt).
template <typename Controller, typename State, typename... Shared>
auto controller_tick(Controller& controller, double t, const State& x, double dt,
                     const Shared&... shared) {
  if constexpr (requires { controller.update(t, x, dt, shared...); })
    return controller.update(t, x, dt, shared...);
  else
    return controller.update(t, x, dt);
}

// observe(t, x, u, dt, shared..., references...) if the observer takes what the step shares and
// the references, else observe(t, x, u, dt, references...), else observe(t, x, u, dt).
template <typename Observer, typename State, typename Input, typename... Shared,
          typename... References>
FailureKind observe_sample(Observer& observe, double t, const State& x, const Input& u, double dt,
                           const std::tuple<Shared...>& shared,
                           const std::tuple<References...>& references) {
  return std::apply(
      [&](const auto&... s) {
        return std::apply(
            [&](const auto&... r) -> FailureKind {
              if constexpr (std::is_invocable_v<Observer&, double, const State&, const Input&,
                                                double, const Shared&..., const References&...>)
                return observe(t, x, u, dt, s..., r...);
              else if constexpr (std::is_invocable_v<Observer&, double, const State&, const Input&,
                                                     double, const References&...>)
                return observe(t, x, u, dt, r...);
              else
                return observe(t, x, u, dt);
            },
            references);
      },
      shared);
}

// The default `references` of run_closed_loop: nothing to share.
struct NoReferences {
  std::tuple<> operator()(double) const { return {}; }
};

// `references(t)` returns a std::tuple of what the law and the observer share at t.
template <typename Plant, typename Controller, typename State, typename Observer,
          typename References = NoReferences>
RunStatus run_closed_loop(const Plant& plant, Controller& controller, State& x, double duration_s,
                          const SimulationOptions& opt, Observer&& observe,
                          const References& references = {}) {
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
  // What a step computes from x once for the plant, the law and the observer: the attitude's
  // trigonometry, or nothing.
  const auto shared_at = [&](const State& s) {
    if constexpr (kSharedTrig)
      return std::tuple(plant.attitude_trig(s));
    else
      return std::tuple<>();
  };
  Input u = controller.update(0.0, x, control_dt);
  plant.apply_input(x, u);
  int since_update = 0;  // steps since the last controller update (a counter: no division)
  for (long k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * opt.dt_s;
    // What the plant's derivative at x and the controller share (apply_input changes rotor
    // states only), and the references at t.
    const auto shared = shared_at(x);
    const auto refs = references(t);
    if (since_update == period) {
      u = std::apply(
          [&](const auto&... s) {
            return std::apply(
                [&](const auto&... r) {
                  return controller_tick(controller, t, x, control_dt, s..., r...);
                },
                refs);
          },
          shared);
      plant.apply_input(x, u);
      since_update = 0;
    }
    ++since_update;
    const FailureKind f = observe_sample(observe, t, x, u, opt.dt_s, shared, refs);
    if (f != FailureKind::kNone) {
      status = {true, f, t, k};
      return status;
    }
    // Whether x is finite after the step: RK4 tests a double state (the quadrotor's before writing
    // it, rk4.hpp), a Jet state is tested here; an ensemble's observer judges its lanes.
    bool finite = true;
    if (opt.integrator == Integrator::kRk4) {
      std::apply([&](const auto&... s) { finite = rk4_advance(plant, t, x, u, opt.dt_s, s...); },
                 shared);
      if constexpr (kScalarState && !std::is_same_v<typename State::Scalar, double>)
        finite = all_finite(x);
    } else if constexpr (kScalarState) {
      dormand_prince(plant, t, t + opt.dt_s, x, u, oracle);
      finite = all_finite(x);
    } else {
      throw std::invalid_argument("run_closed_loop: an ensemble flies RK4 only");
    }
    if constexpr (kScalarState) {
      if (!finite) {
        status = {true, FailureKind::kNonFinite, t + opt.dt_s, k + 1};
        return status;
      }
    }
  }
  status.steps = n;
  const double t_end = static_cast<double>(n) * opt.dt_s;
  const FailureKind f = observe_sample(observe, t_end, x, u, 0.0, shared_at(x), references(t_end));
  if (f != FailureKind::kNone) status = {true, f, t_end, n};
  return status;
}

}  // namespace quadtune
