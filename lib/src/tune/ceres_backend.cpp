// Ceres back end: Levenberg–Marquardt trust region on the problem's residuals with its bounds.
// Ceres minimises ½ Σ r²; the recorder keeps the point of least J (for the gain problem the
// residuals are sampled tracking errors, so the two agree in spirit, not in value).
#include <ceres/ceres.h>

#include "backends.hpp"

namespace quadtune {
namespace {

class ResidualCost : public ceres::CostFunction {
 public:
  ResidualCost(TuningProblem& p, EvaluationRecorder& rec) : p_(p), rec_(rec) {
    set_num_residuals(p.num_residuals());
    mutable_parameter_block_sizes()->push_back(p.dimension());
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const double* x = parameters[0];
    p_.residuals(x, residuals, jacobians && jacobians[0] ? jacobians[0] : nullptr);
    rec_.record(x, p_.cost(x, nullptr));  // the problem shares one simulation between the two
    return true;
  }

 private:
  TuningProblem& p_;
  EvaluationRecorder& rec_;
};

class BudgetCallback : public ceres::IterationCallback {
 public:
  explicit BudgetCallback(const EvaluationRecorder& rec) : rec_(rec) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary&) override {
    return rec_.should_stop() ? ceres::SOLVER_TERMINATE_SUCCESSFULLY : ceres::SOLVER_CONTINUE;
  }

 private:
  const EvaluationRecorder& rec_;
};

}  // namespace

OptimizerResult run_ceres(TuningProblem& p, const OptimizerOptions& o, EvaluationRecorder& rec) {
  const int n = p.dimension();
  std::vector<double> x = p.start();
  const std::vector<double> lo = p.lower(), hi = p.upper();
  for (int i = 0; i < n; ++i) x[i] = std::clamp(x[i], lo[i], hi[i]);
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  problem.AddResidualBlock(new ResidualCost(p, rec), nullptr, x.data());
  for (int i = 0; i < n; ++i) {
    problem.SetParameterLowerBound(x.data(), i, lo[i]);
    problem.SetParameterUpperBound(x.data(), i, hi[i]);
  }
  BudgetCallback budget(rec);
  ceres::Solver::Options so;
  so.minimizer_type = ceres::TRUST_REGION;
  so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = o.max_evaluations;
  so.function_tolerance = o.relative_tolerance;
  so.parameter_tolerance = o.relative_tolerance;
  so.gradient_tolerance = 1e-12;
  if (o.max_time_s > 0.0) so.max_solver_time_in_seconds = o.max_time_s;
  so.num_threads = 1;  // the problem parallelises its own evaluations
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  so.callbacks.push_back(&budget);
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  Termination t = Termination::kConverged;
  if (rec.should_stop()) {
    t = rec.stop_reason();
  } else if (summary.termination_type == ceres::NO_CONVERGENCE) {
    t = summary.iterations.size() > static_cast<size_t>(o.max_evaluations)
            ? Termination::kMaxEvaluations
            : Termination::kMaxTime;
  } else if (summary.termination_type == ceres::FAILURE ||
             summary.termination_type == ceres::USER_FAILURE) {
    t = Termination::kFailure;
  }
  return rec.result(t, ceres::TerminationTypeToString(summary.termination_type) +
                           std::string(": ") + summary.message);
}

}  // namespace quadtune
