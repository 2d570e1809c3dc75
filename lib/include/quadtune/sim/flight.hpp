// The one flight kernel: a quadrotor law of any scalar T flies a scenario on a plant.
// quadtune-sim (simulate_quadrotor), the tuner's case flights, the batch comparison and the
// validation all go through fly(); they differ only in what they record per sample (a
// trajectory row, residuals) through the `sink`.
//
//   MissionAccumulatorT<T> acc = mission_accumulator<T>(plant, scenario, true);
//   QuadState<T> x;
//   RunStatus st = fly(plant, law, scenario, options, acc, x, [](double, auto&, auto&, double) {});
#pragma once

#include <cmath>
#include <numbers>
#include <tuple>

#include "quadtune/metrics/mission_accumulator.hpp"
#include "quadtune/model/quadrotor.hpp"
#include "quadtune/model/trim.hpp"
#include "quadtune/reference/reference_cursor.hpp"
#include "quadtune/reference/scenario.hpp"
#include "quadtune/sim/closed_loop.hpp"
#include "quadtune/sim/sensed_law.hpp"

namespace quadtune {

// The accumulator of a mission on `plant`: effort relative to the hover trim (voltages, or rotor
// speeds with ideal rotors), saturation against the input's range, command jitter with sensor
// noise.
template <typename T>
MissionAccumulatorT<T> mission_accumulator(const QuadrotorPlant& plant, const Scenario& scenario,
                                           bool spec_metrics) {
  const HoverTrim trim = hover_trim(plant.params, plant.mass.at(0.0));
  const bool volts = !plant.ideal_rotors;
  MissionAccumulatorT<T> acc(
      scenario, volts ? trim.voltage : trim.rotor_speed_rad_s, trim.rotor_speed_rad_s,
      volts ? max_rotor_input(plant.params.motor) : max_rotor_speed(plant.params.motor), volts,
      spec_metrics);
  if (plant.params.sensing.noisy()) acc.track_command_jitter();
  return acc;
}

// Flies `law` from the scenario's initial state for its duration; x ends as the final state.
// Every sample goes to `acc` (with the references at t, the sample a law ticking at t is handed),
// then to sink(t, x, u, dt); the run fails when roll or pitch reach the attitude limit or the
// position error exceeds its bound (SimulationOptions).
template <typename T, typename Law, typename Sink>
RunStatus fly(const QuadrotorPlant& plant, Law& law, const Scenario& scenario,
              const SimulationOptions& opt, MissionAccumulatorT<T>& acc, QuadState<T>& x,
              Sink&& sink) {
  x = initial_state(plant, scenario).template cast<T>();
  const double max_att = opt.max_attitude_deg * std::numbers::pi / 180.0;
  // The law ticks through the vehicle's sensing (nothing, for the thesis vehicle).
  SensedLaw<Law&, T> sensed(law, plant.params.sensing, opt.dt_s * opt.controller_period_steps,
                            std::span<const std::uint64_t>(&plant.noise_stream, 1));
  sensed.reset(0.0, x);
  auto observe = [&](double t, const QuadState<T>& s, const QuadInput<T>& u, double dt,
                     const EulerTrig<T>& trig, const QuadReferenceSample& r) -> FailureKind {
    acc.add(t, s, u, law.allocation_limited(), dt, trig, r);
    sink(t, s, u, dt);
    if (std::abs(value_of(s[idx::phi])) >= max_att || std::abs(value_of(s[idx::theta])) >= max_att)
      return FailureKind::kAttitudeLimit;
    // Written so that a NaN error (a reference or state gone non-finite) counts as a failure.
    if (!(acc.last_position_error_m() <= opt.max_position_error_m))
      return FailureKind::kPositionError;
    return FailureKind::kNone;
  };
  // The references at t, sampled once a step for the law and the metrics.
  // (ReferenceCursor: a signal is re-evaluated only when its sample can have changed.)
  ReferenceCursor cursor(scenario.reference);
  auto references = [&](double t) { return std::tuple<const QuadReferenceSample&>(cursor.at(t)); };
  return run_closed_loop(plant, sensed, x, scenario.duration_s, opt, observe, references);
}

}  // namespace quadtune
