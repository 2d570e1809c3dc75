// The tune report (DESIGN "tune"): schema quadtune.tune/1.
//   {"schema", "controller", "law", "scenarios": [{"name", "weight"}], "optimizer", "seed",
//    "threads", "evaluations", "elapsed_s", "termination": {"reason", "message"},
//    "gradient": "jet" | "central-difference" | "none",
//    "gradient_kernel": "portable" | "x86-64-v3" | "x86-64-v4" | null, "free": [names],
//    "objective": {"weights", "robust", "plants": [descriptions]},
//    "initial": {"gains", "cost", "metrics"}, "best": {"gains", "cost", "metrics", "margins",
//    "robust": {"scenario_mean", "scenario_worst", "cases": [...]}},
//    "constraints": [{"name", "sense", "bound", "value", "met"}],
//    "history": [[evaluation, cost, best_so_far], ...],
//    "validation": [{"scenario", "regressed", "initial" {metrics}, "best" {metrics},
//                    "plants": [{"plant", "regressed", "why", "initial", "best"}]}],
//    "regressed": true when the tuned gains do worse than the start on any validation flight}
// Validation metrics are {"failed", "failure_time_s", "metrics"} as under "metrics"; the
// scenario's "initial"/"best" are those of the nominal plant.
// "metrics" maps each scenario to its flight on the nominal plant: {"failed", "failure_time_s",
// "metrics" (as in the sim report)}. "margins" (initial and best) are the PID's at hover on the
// nominal plant (margins_json), null for the other controllers.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "quadtune/linear/loop_analysis.hpp"
#include "quadtune/tune/gain_problem.hpp"
#include "quadtune/tune/optimizer.hpp"
#include "quadtune/tune/validation.hpp"

namespace quadtune {

inline constexpr const char* kTuneSchema = "quadtune.tune/1";

struct TuneOutcome {
  const GainProblem* problem = nullptr;
  OptimizerOptions optimizer;
  OptimizerResult result;
  int threads = 1;
  GainEvaluation initial, best;                       // at the start and best points, every case
  std::vector<QuadrotorRun> initial_runs, best_runs;  // each scenario on the nominal plant
  std::optional<LoopAnalysis> initial_analysis, best_analysis;  // PID: margins at hover
  std::vector<ScenarioValidation> validation;                   // scenarios flown, not tuned on
};

// {"stable", "max_real_eigenvalue", "loops": [... as in the linearize report, without
// loop_transfer], "multiloop_disk_margin_alpha"}.
nlohmann::ordered_json margins_json(const LoopAnalysis& a);

nlohmann::ordered_json tune_report(const TuneOutcome& o);

// The best gains as a config fragment: {"schema": "quadtune.config/1", "controller": {"type"},
// "gains": {...}} — a valid --config or --gains for every tool.
nlohmann::ordered_json gains_fragment(ControllerKind kind, const NamedGains& gains);

}  // namespace quadtune
