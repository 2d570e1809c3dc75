// NLopt back end: any algorithm by name; a global algorithm spends global_fraction of the
// budget and the local algorithm polishes its best with the rest.
#include <algorithm>
#include <cmath>
#include <nlopt.hpp>

#include "backends.hpp"

namespace quadtune {
namespace {

struct Context {
  TuningProblem* problem;
  EvaluationRecorder* recorder;
  std::vector<double> jacobian;  // m x n, for the constraints
};

double objective(unsigned /*n*/, const double* x, double* gradient, void* data) {
  auto* c = static_cast<Context*>(data);
  if (c->recorder->should_stop()) throw nlopt::forced_stop();
  return c->recorder->cost(x, gradient);
}

// result_i = c_i(x) − b_i (at most) or b_i − c_i(x) (at least): NLopt wants result <= 0.
void constraints(unsigned m, double* result, unsigned n, const double* x, double* gradient,
                 void* data) {
  auto* c = static_cast<Context*>(data);
  const auto& specs = c->problem->constraints();
  c->jacobian.resize(static_cast<size_t>(m) * n);
  c->problem->constraint_values(x, result, gradient ? c->jacobian.data() : nullptr);
  for (unsigned i = 0; i < m; ++i) {
    const double sign = specs[i].at_most ? 1.0 : -1.0;
    result[i] = sign * (result[i] - specs[i].bound);
    if (gradient)
      for (unsigned j = 0; j < n; ++j) gradient[i * n + j] = sign * c->jacobian[i * n + j];
  }
}

const char* result_name(nlopt::result r) {
  return nlopt_result_to_string(static_cast<nlopt_result>(r));
}

// One NLopt run of `algorithm` from x with at most max_evals evaluations.
std::string run_one(const std::string& algorithm, TuningProblem& p, const OptimizerOptions& o,
                    EvaluationRecorder& rec, std::vector<double>& x, int max_evals,
                    bool* converged) {
  const unsigned n = static_cast<unsigned>(p.dimension());
  nlopt::opt opt(algorithm.c_str(), n);
  const std::vector<double> lo = p.lower(), hi = p.upper();
  opt.set_lower_bounds(lo);
  opt.set_upper_bounds(hi);
  Context ctx{&p, &rec, {}};
  opt.set_min_objective(objective, &ctx);
  const size_t m = p.constraints().size();
  if (m > 0) opt.add_inequality_mconstraint(constraints, &ctx, std::vector<double>(m, 1e-8));
  if (algorithm.rfind("G_MLSL", 0) == 0 || algorithm.rfind("AUGLAG", 0) == 0) {
    nlopt::opt local(o.local_algorithm.c_str(), n);
    local.set_xtol_rel(o.relative_tolerance);
    local.set_ftol_rel(o.relative_tolerance);
    opt.set_local_optimizer(local);
  }
  opt.set_maxeval(std::max(1, max_evals));
  if (o.max_time_s > 0.0) opt.set_maxtime(std::max(1e-3, o.max_time_s - rec.elapsed_s()));
  opt.set_xtol_rel(o.relative_tolerance);
  opt.set_ftol_rel(o.relative_tolerance);
  std::vector<double> step(n);
  for (unsigned i = 0; i < n; ++i) step[i] = std::max(1e-12, o.initial_step * (hi[i] - lo[i]));
  opt.set_initial_step(step);
  for (unsigned i = 0; i < n; ++i) x[i] = std::clamp(x[i], lo[i], hi[i]);
  nlopt::srand(o.seed);  // stochastic algorithms: the same seed gives the same search
  double f = 0.0;
  *converged = false;
  try {
    const nlopt::result r = opt.optimize(x, f);
    *converged = r == nlopt::SUCCESS || r == nlopt::STOPVAL_REACHED || r == nlopt::FTOL_REACHED ||
                 r == nlopt::XTOL_REACHED;
    return result_name(r);
  } catch (const nlopt::forced_stop&) {
    return "NLOPT_FORCED_STOP";
  } catch (const nlopt::roundoff_limited&) {
    *converged = true;  // as good as it gets in floating point
    return "NLOPT_ROUNDOFF_LIMITED";
  } catch (const std::exception& e) {
    return std::string("NLOPT_FAILURE: ") + e.what();
  }
}

}  // namespace

bool nlopt_is_global(const std::string& a) {
  return a.rfind("GN_", 0) == 0 || a.rfind("GD_", 0) == 0 || a.rfind("G_MLSL", 0) == 0;
}

bool nlopt_uses_gradient(const std::string& a) {
  if (a.rfind("LD_", 0) == 0 || a.rfind("GD_", 0) == 0) return true;
  return false;
}

bool nlopt_supports_constraints(const std::string& a) {
  for (const char* c : {"LN_COBYLA", "LD_SLSQP", "LD_MMA", "LD_CCSAQ", "GN_ISRES", "GN_ORIG_DIRECT",
                        "GN_ORIG_DIRECT_L", "AUGLAG", "AUGLAG_EQ", "LD_AUGLAG", "LN_AUGLAG"})
    if (a == c) return true;
  return false;
}

OptimizerResult run_nlopt(TuningProblem& p, const OptimizerOptions& o, EvaluationRecorder& rec) {
  std::vector<double> x = p.start();
  bool converged = false;
  const bool global = nlopt_is_global(o.algorithm);
  const int global_budget =
      global ? std::max(1, static_cast<int>(o.global_fraction * o.max_evaluations))
             : o.max_evaluations;
  std::string message = run_one(o.algorithm, p, o, rec, x, global_budget, &converged);
  // A local search that converged on this rugged landscape (saturations, clamps) often improves
  // again when restarted with a fresh trust region at its best point: restart while a run gains
  // more than the tolerance and budget remains.
  for (int restart = 1; !global && converged && !rec.should_stop() &&
                        rec.remaining_evaluations() > 2 * p.dimension();
       ++restart) {
    const double before = rec.result(Termination::kConverged, "").best_cost;
    x = rec.result(Termination::kConverged, "").best_x;
    const std::string again =
        run_one(o.algorithm, p, o, rec, x, rec.remaining_evaluations(), &converged);
    const double after = rec.result(Termination::kConverged, "").best_cost;
    message += "; restart " + std::to_string(restart) + ": " + again;
    if (!(after < before - o.relative_tolerance * std::abs(before))) break;
  }
  if (global && !rec.should_stop() && !o.local_algorithm.empty()) {
    // Polish the global search's best point (a constrained problem needs a constrained polish).
    std::string local = o.local_algorithm;
    if (!p.constraints().empty() && !nlopt_supports_constraints(local)) local = "LN_COBYLA";
    const OptimizerResult so_far = rec.result(Termination::kConverged, "");
    x = so_far.best_x;
    const std::string polish =
        run_one(local, p, o, rec, x, rec.remaining_evaluations(), &converged);
    message += "; polish " + local + ": " + polish;
  }
  const Termination t = rec.should_stop() ? rec.stop_reason()
                        : converged       ? Termination::kConverged
                        : message.find("MAXEVAL") != std::string::npos
                            ? Termination::kMaxEvaluations
                        : message.find("MAXTIME") != std::string::npos ? Termination::kMaxTime
                                                                       : Termination::kFailure;
  return rec.result(t, message);
}

}  // namespace quadtune
