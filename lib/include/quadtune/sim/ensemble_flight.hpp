// Up to kLaneWidth sampled plants flown in lockstep by one law: the plants ride in
// the lanes of an ensemble scalar (lanes.hpp), so the one kernel (run_closed_loop), the plant,
// the law and the accumulator are the templates a scalar flight uses. Each lane keeps its own
// failure: it stops counting at its failure time and the others fly on; every lane's figures
// equal the scalar flight of its plant (tests/ensemble_test.cpp).
//
//   std::vector<QuadrotorPlant> plants = ...;   // 1 … kLaneWidth of them
//   CascadePidT<EnsembleScalar> law(nominal, scenario.reference, gains);
//   EnsembleFlight f = fly_ensemble(plants, law, scenario, SimulationOptions{});
//   f.status[2], f.acc.metrics(2), lane_terms(f.acc.terms(), 2)
#pragma once

#include <array>
#include <cmath>
#include <numbers>
#include <span>
#include <stdexcept>
#include <tuple>

#include "quadtune/metrics/mission_accumulator.hpp"
#include "quadtune/model/plant_lanes.hpp"
#include "quadtune/model/trim.hpp"
#include "quadtune/reference/reference_cursor.hpp"
#include "quadtune/reference/scenario.hpp"
#include "quadtune/sim/closed_loop.hpp"
#include "quadtune/sim/sensed_law.hpp"
#include "quadtune/simd/lane_math.hpp"

namespace quadtune {

struct EnsembleFlight {
  std::array<RunStatus, kLaneWidth> status{};
  MissionAccumulatorT<EnsembleScalar> acc;
  QuadState<EnsembleScalar> final_state;
};

// Each plant's accumulator inputs (hover trim, input range) in its lane.
inline MissionAccumulatorT<EnsembleScalar> ensemble_accumulator(
    std::span<const QuadrotorPlant> plants, const Scenario& scenario) {
  EnsembleScalar hover, hover_speed, max_input;
  for (int i = 0; i < kLaneWidth; ++i) {
    const QuadrotorPlant& p = plants[std::min(static_cast<size_t>(i), plants.size() - 1)];
    const HoverTrim trim = hover_trim(p.params, p.mass.at(0.0));
    hover.set(i, p.ideal_rotors ? trim.rotor_speed_rad_s : trim.voltage);
    hover_speed.set(i, trim.rotor_speed_rad_s);
    max_input.set(
        i, p.ideal_rotors ? max_rotor_speed(p.params.motor) : max_rotor_input(p.params.motor));
  }
  MissionAccumulatorT<EnsembleScalar> acc(scenario, hover, hover_speed, max_input,
                                          !plants[0].ideal_rotors, false);
  if (plants[0].params.sensing.noisy()) acc.track_command_jitter();
  return acc;
}

// Flies `plants` (1 … kLaneWidth, same rotor model) with `law` from the scenario's initial
// state for its duration, RK4 only (the adaptive oracle is scalar). Failure rules as fly()'s
// (sim/flight.hpp); a lane whose state turns non-finite fails with kNonFinite at that sample.
template <typename Law>
EnsembleFlight fly_ensemble(std::span<const QuadrotorPlant> plants, Law& law,
                            const Scenario& scenario, const SimulationOptions& opt) {
  using L = EnsembleScalar;
  using M = MaskOf<L>;
  if (plants.empty() || plants.size() > static_cast<size_t>(kLaneWidth))
    throw std::invalid_argument("fly_ensemble: 1 to kLaneWidth plants");
  if (opt.integrator != Integrator::kRk4)
    throw std::invalid_argument("fly_ensemble: an ensemble flies RK4 only");
  const QuadrotorPlantT<L> plant = pack_plants<kLaneWidth>(plants);
  EnsembleFlight f{{}, ensemble_accumulator(plants, scenario), {}};
  QuadState<L>& x = f.final_state;
  for (int i = 0; i < kLaneWidth; ++i) {
    const QuadState<double> x0 =
        initial_state(plants[std::min(static_cast<size_t>(i), plants.size() - 1)], scenario);
    for (int j = 0; j < kStateSize; ++j) x[j].set(i, x0[j]);
  }
  const double max_att = opt.max_attitude_deg * std::numbers::pi / 180.0;
  std::array<std::uint64_t, kLaneWidth> streams{};
  for (int i = 0; i < kLaneWidth; ++i)
    streams[i] = plants[std::min(static_cast<size_t>(i), plants.size() - 1)].noise_stream;
  SensedLaw<Law&, L> sensed(law, plants[0].params.sensing, opt.dt_s * opt.controller_period_steps,
                            streams);
  sensed.reset(0.0, x);
  M failed(false);
  long k = 0;  // the sample's step index
  auto fail = [&](const M& now, FailureKind kind, double t) {
    if (!any_lane(now)) return;  // the common case
    for (int i = 0; i < kLaneWidth; ++i)
      if (now[i]) f.status[i] = {true, kind, t, k};
    failed = failed || now;
    f.acc.stop_lanes(now);
  };
  auto observe = [&](double t, const QuadState<L>& s, const QuadInput<L>& u, double dt,
                     const EulerTrig<L>& trig, const QuadReferenceSample& r) -> FailureKind {
    L residue(0.0);  // Σ (x − x): 0 in a lane whose state is finite, NaN otherwise
    for (int j = 0; j < kStateSize; ++j) residue += s[j] - s[j];
    const M finite = isfinite(residue);
    if (!all_lanes(finite)) fail(!finite && !failed, FailureKind::kNonFinite, t);
    f.acc.add(t, s, u, law.allocation_limited(), dt, trig, r);
    const L phi = abs_value(s[idx::phi]), theta = abs_value(s[idx::theta]);
    fail((phi >= L(max_att) || theta >= L(max_att)) && !failed, FailureKind::kAttitudeLimit, t);
    fail(f.acc.last_position_error_m() > L(opt.max_position_error_m) && !failed,
         FailureKind::kPositionError, t);
    ++k;
    return all_lanes(failed) ? FailureKind::kNonFinite : FailureKind::kNone;
  };
  // Every lane flies the same references: sampled once a step for the law and the metrics.
  // (ReferenceCursor: a signal is re-evaluated only when its sample can have changed.)
  ReferenceCursor cursor(scenario.reference);
  auto references = [&](double t) { return std::tuple<const QuadReferenceSample&>(cursor.at(t)); };
  run_closed_loop(plant, sensed, x, scenario.duration_s, opt, observe, references);
  const long n = std::lround(scenario.duration_s / opt.dt_s);
  for (int i = 0; i < kLaneWidth; ++i)
    if (!f.status[i].failed) f.status[i].steps = n;
  return f;
}

}  // namespace quadtune
