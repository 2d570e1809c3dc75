// The optimizer back ends (internal): each runs to its own stopping rule or the recorder's
// budget and returns the recorder's best.
#pragma once

#include "evaluation_recorder.hpp"

namespace quadtune {

OptimizerResult run_nlopt(TuningProblem& p, const OptimizerOptions& o, EvaluationRecorder& rec);
OptimizerResult run_ceres(TuningProblem& p, const OptimizerOptions& o, EvaluationRecorder& rec);
OptimizerResult run_ipopt(TuningProblem& p, const OptimizerOptions& o, EvaluationRecorder& rec);

// NLopt algorithm names: global ones need finite bounds and get a local polish.
bool nlopt_is_global(const std::string& algorithm);
bool nlopt_uses_gradient(const std::string& algorithm);
bool nlopt_supports_constraints(const std::string& algorithm);

}  // namespace quadtune
