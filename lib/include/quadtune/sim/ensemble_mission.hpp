// Missions that differ only in their plant (and, for a tuner's candidates, their gains), flown
// together in SIMD lanes: the one place the batch comparison and robust tuning decide whether
// missions can share an ensemble flight and fly it (plants, law, gains), as run_mission is for
// one mission.
//
// A portable x86-64 build carries, beside its own two-lane (SSE2) ensemble, the same ensemble
// flight compiled for AVX2 (x86-64-v3, 4 lanes) and AVX-512 (x86-64-v4, 8 lanes), and flies the
// widest one this processor runs (lib/isa_objects/, the kernels the gradients use too). Each
// operation rounds as in the portable build (no FMA contraction); only libmvec's sin, cos and
// asin of that width differ, within 4 ulp, so a lane equals its plant's scalar flight to about
// 1e-14 in every kernel (tests/ensemble_kernel_test.cpp).
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "quadtune/control/named_gains.hpp"
#include "quadtune/metrics/mission_accumulator.hpp"
#include "quadtune/metrics/quadrotor_metrics.hpp"
#include "quadtune/sim/mission.hpp"
#include "quadtune/sim/options.hpp"

namespace quadtune {

// True when `count` missions like m are worth one ensemble flight: more than one, a quadrotor
// scenario (every quadrotor law has an ensemble instance, control/registry.hpp), RK4.
bool flies_in_lanes(const Mission& m, size_t count);

// One lane of an ensemble flight: what the batch comparison and robust tuning read.
struct LaneFlight {
  RunStatus status;
  CostTerms<double> terms;              // the tuner's cost terms (time averages)
  double final_position_error_m = 0.0;  //
  QuadrotorMetrics metrics;             // the SPEC §6 metrics an ensemble keeps (no axes, steps)
};

// The ensemble kernels this processor runs in this build, widest first; "portable" (the build's
// own instruction set, kLaneWidth lanes) always last.
std::vector<std::string> ensemble_kernel_isas();

// The lanes of kernel `isa` (0 when it is not available here), and of the kernel ensembles fly
// in: the first of ensemble_kernel_isas().
int ensemble_lanes(std::string_view isa);
int ensemble_lanes();

// The most missions one ensemble flight takes, and the size of the groups batches of plants
// are cut into (the batch comparison, robust tuning): the widest kernel's lanes, the same on
// every processor, so that a batch is cut alike on every machine and MPI rank. A kernel of
// fewer lanes flies a group as several ensembles.
inline constexpr int kEnsembleGroup = 8;

// Flies missions (1 … kEnsembleGroup; the same law, reference, duration and options, each its
// own perturbed plant) in the lanes of ensembles with `gains`: one LaneFlight per mission.
std::vector<LaneFlight> fly_in_lanes(std::span<const Mission> missions, const NamedGains& gains);

// Missions[i] flown with gains[i] (1 … kEnsembleGroup of each): candidate gain sets, crossed
// with plants, in the lanes of ensembles. The missions share their law, reference, duration and
// options. A lane's figures do not depend on what flies in the other lanes: each candidate's
// are the same bits whatever it is flown with.
std::vector<LaneFlight> fly_in_lanes(std::span<const Mission* const> missions,
                                     std::span<const NamedGains* const> gains);

// The same in the kernel named (ensemble_kernel_isas()): for the tests and the benchmarks.
// Throws std::invalid_argument when it is not available here.
std::vector<LaneFlight> fly_in_lanes_with(std::string_view isa, std::span<const Mission> missions,
                                          const NamedGains& gains);
std::vector<LaneFlight> fly_in_lanes_with(std::string_view isa,
                                          std::span<const Mission* const> missions,
                                          std::span<const NamedGains* const> gains);

}  // namespace quadtune
