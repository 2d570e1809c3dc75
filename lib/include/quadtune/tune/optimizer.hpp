// Optimizer back ends behind one call: NLopt (any algorithm by name, a global search
// polished by a local one), Ceres (trust region on the residual form), Ipopt (interior point
// with the problem's nonlinear constraints), CMA-ES (a population search whose generations are
// evaluated as batches, with restarts and an NLopt polish). Every back end sees the problem only
// through TuningProblem, stops on the same budget (evaluations, time, interrupt) and returns the
// best point any evaluation found.
//
//   OptimizerOptions o;
//   std::string why;
//   parse_optimizer("nlopt:GN_CRS2_LM", &o, &why);
//   OptimizerResult r = optimize(problem, o, RunControl{});
#pragma once

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "quadtune/tune/problem.hpp"

namespace quadtune {

enum class Backend { kNlopt, kCeres, kIpopt, kCmaes };

struct OptimizerOptions {
  Backend backend = Backend::kNlopt;
  std::string algorithm = "LN_BOBYQA";        // NLopt algorithm (nlopt_algorithm_from_string)
  std::string local_algorithm = "LN_BOBYQA";  // NLopt polish after a global algorithm
  double global_fraction = 0.7;      // share of the evaluation budget a global search may use
  int max_evaluations = 1000;        // cost evaluations (a gradient evaluation counts once)
  double max_time_s = 0.0;           // wall-clock budget; 0 = none
  double relative_tolerance = 1e-4;  // on x (NLopt) and on J (NLopt, Ceres, Ipopt)
  double initial_step = 0.3;  // NLopt local algorithms: first step, as a fraction of the range
  // NLopt local algorithms: once a restart from the best point gains nothing, restart from a
  // random point within ±perturbation of each range around it (0: stop instead).
  double perturbation = 0.1;
  unsigned long seed = 0;  // NLopt stochastic algorithms, CMA-ES
  int population = 0;      // CMA-ES: the first run's λ (0: 4 + ⌊3 ln n⌋)
  // CMA-ES: the first step σ0 as a fraction of each range. Small, because a gain vector far
  // from a flying one crashes: on the thesis PID's aerodrome problem 0.08 found lower J than
  // 0.3, 0.15 or 0.05 over seeds 1–5 (docs/tuning.md).
  double cmaes_initial_step = 0.08;
  // CMA-ES: a factor on Hansen's covariance learning rates c_1 and c_μ; 0: clamp(25 n² / B, 1, 4)
  // for n variables and a budget of B evaluations. On the thesis PID's aerodrome problem (n 18)
  // the factor 4 found lower J at 400, 1000 and 2000 evaluations over seeds 1–10 than 1, 3 or 5,
  // and 1 the lower minimum at 10 000 (docs/tuning.md).
  double cmaes_learning_rate = 0.0;
  std::string name() const;    // "nlopt:LN_BOBYQA", "ceres", "ipopt", "cmaes"
  bool uses_gradient() const;  // Ceres, Ipopt and NLopt's LD_ / GD_ algorithms
};

// "nlopt:<ALGORITHM>", "ceres", "ipopt", "cmaes" (CMA-ES on the whole budget) or
// "cmaes+nlopt:<LOCAL>" (CMA-ES on global_fraction of it, then LOCAL polishes its best) into o;
// false with the reason otherwise.
bool parse_optimizer(const std::string& text, OptimizerOptions* o, std::string* why);

// The problem and back end agree (constraints need a constrained algorithm, Ceres needs
// residuals, global NLopt algorithms need finite bounds); false with the reason otherwise.
bool check_compatible(const OptimizerOptions& o, const TuningProblem& p, std::string* why);

struct Progress {
  int evaluations = 0;
  int max_evaluations = 0;
  double best_cost = 0.0;
  double elapsed_s = 0.0;
};

struct RunControl {
  const std::atomic<bool>* interrupt = nullptr;      // set (e.g. by SIGINT): stop soon
  std::function<void(const Progress&)> on_progress;  // called after each evaluation
};

struct HistoryEntry {
  int evaluation = 0;
  double cost = 0.0;
  double best_so_far = 0.0;
  double elapsed_s = 0.0;  // wall time since the start of optimize()
};

enum class Termination {
  kConverged,  // the back end met its tolerance
  kMaxEvaluations,
  kMaxTime,
  kInterrupted,
  kFailure,  // the back end gave up (see message)
};
const char* termination_name(Termination t);  // "converged", "max-evaluations", ...

struct OptimizerResult {
  std::vector<double> best_x;
  double best_cost = 0.0;
  std::vector<double> best_constraints;  // c_i at best_x (user units)
  bool feasible = true;                  // best_x meets every constraint (within 1e-6)
  double start_cost = 0.0;
  int evaluations = 0;
  double elapsed_s = 0.0;
  Termination termination = Termination::kConverged;
  std::string message;  // the back end's own word, e.g. "NLOPT_XTOL_REACHED"
  std::vector<HistoryEntry> history;
};

OptimizerResult optimize(TuningProblem& problem, const OptimizerOptions& o,
                         const RunControl& control);

}  // namespace quadtune
