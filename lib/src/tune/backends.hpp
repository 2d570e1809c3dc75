// The optimizer back ends (internal): each runs to its own stopping rule or the recorder's
// budget and returns the recorder's best.
#pragma once

#include <functional>
#include <nlopt.hpp>

#include "evaluation_recorder.hpp"

namespace quadtune {

OptimizerResult run_nlopt(TuningProblem& p, const OptimizerOptions& o, EvaluationRecorder& rec);
OptimizerResult run_ceres(TuningProblem& p, const OptimizerOptions& o, EvaluationRecorder& rec);
OptimizerResult run_ipopt(TuningProblem& p, const OptimizerOptions& o, EvaluationRecorder& rec);
OptimizerResult run_cmaes(TuningProblem& p, const OptimizerOptions& o, EvaluationRecorder& rec);

// One local NLopt search of `algorithm` from x (updated to its end) with at most max_evals
// evaluations; a constrained problem takes LN_COBYLA when the algorithm takes no constraints.
// Returns NLopt's word for how it ended.
std::string nlopt_local_search(const std::string& algorithm, TuningProblem& p,
                               const OptimizerOptions& o, EvaluationRecorder& rec,
                               std::vector<double>& x, int max_evals, bool* converged);

// An NLopt search of `algorithm` on p's bounds with o's tolerances, first step and (for MLSL
// and the augmented Lagrangians) subsidiary, at most max_evals evaluations; the caller sets the
// objective and constraints.
nlopt::opt nlopt_configured(const std::string& algorithm, const TuningProblem& p,
                            const OptimizerOptions& o, int max_evals);

// When a lockstep search ends before the budget does: true with the start and evaluation budget
// of the next search in its slot (the `count`th refill of `slot`), false to leave the slot
// empty. It must depend only on its arguments and the recorder's state.
using LockstepRefill =
    std::function<bool(size_t slot, int count, std::vector<double>* start, int* max_evals)>;

// Derivative-free NLopt searches of `algorithm` from each of `starts` at once, each with at
// most max_evals_each evaluations, their points evaluated together in batches (so that they fly
// in lanes), each slot refilled while `refill` says so; the recorder keeps the best of all.
// Returns a summary of how they ended.
std::string nlopt_lockstep_search(const std::string& algorithm, TuningProblem& p,
                                  const OptimizerOptions& o, EvaluationRecorder& rec,
                                  const std::vector<std::vector<double>>& starts,
                                  int max_evals_each, const LockstepRefill& refill);

// NLopt algorithm names: global ones need finite bounds and get a local polish.
bool nlopt_is_global(const std::string& algorithm);
bool nlopt_uses_gradient(const std::string& algorithm);
bool nlopt_supports_constraints(const std::string& algorithm);
// MLSL and the augmented Lagrangians minimise through a subsidiary (local) optimizer, which NLopt
// needs before it runs (without one it dereferences null). The subsidiary for `algorithm`:
// `local` when it fits (derivative-free for a derivative-free algorithm, gradient-based for a
// gradient one, taking inequality constraints for an _EQ form of a constrained problem), else
// LN_BOBYQA, LD_MMA or LN_COBYLA.
bool nlopt_needs_subsidiary(const std::string& algorithm);
std::string nlopt_subsidiary(const std::string& algorithm, const std::string& local,
                             bool constrained);

}  // namespace quadtune
