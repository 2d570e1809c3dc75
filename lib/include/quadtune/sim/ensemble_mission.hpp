// Missions that differ only in their plant, flown together in SIMD lanes (issue 15): the one
// place the batch comparison and robust tuning decide whether missions can share an ensemble
// flight and build it (plants, law, gains), as run_mission is for one mission.
#pragma once

#include <span>

#include "quadtune/control/named_gains.hpp"
#include "quadtune/sim/ensemble_flight.hpp"
#include "quadtune/sim/mission.hpp"

namespace quadtune {

// True when `count` missions like m are worth one ensemble flight: more than one, a quadrotor
// scenario (every quadrotor law has an ensemble instance, control/registry.hpp), RK4.
bool flies_in_lanes(const Mission& m, size_t count);

// Flies missions (1 … kLaneWidth; the same law, reference, duration and options, each its own
// perturbed plant) in the lanes of one ensemble with `gains`. The result refers to
// missions[0]'s reference: keep the missions alive while it is read.
EnsembleFlight fly_in_lanes(std::span<const Mission> missions, const NamedGains& gains);

}  // namespace quadtune
