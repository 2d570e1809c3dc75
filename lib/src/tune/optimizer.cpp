#include "quadtune/tune/optimizer.hpp"

#include <nlopt.h>

#include <cmath>

#include "backends.hpp"
#include "quadtune/io/input_error.hpp"

namespace quadtune {

std::string OptimizerOptions::name() const {
  switch (backend) {
    case Backend::kNlopt:
      return "nlopt:" + algorithm;
    case Backend::kCeres:
      return "ceres";
    case Backend::kIpopt:
      return "ipopt";
    case Backend::kCmaes:
      return local_algorithm.empty() ? "cmaes" : "cmaes+nlopt:" + local_algorithm;
  }
  return "?";
}

bool OptimizerOptions::uses_gradient() const {
  if (backend == Backend::kCmaes) return nlopt_uses_gradient(local_algorithm);
  return backend != Backend::kNlopt || nlopt_uses_gradient(algorithm);
}

const char* termination_name(Termination t) {
  switch (t) {
    case Termination::kConverged:
      return "converged";
    case Termination::kMaxEvaluations:
      return "max-evaluations";
    case Termination::kMaxTime:
      return "max-time";
    case Termination::kInterrupted:
      return "interrupted";
    case Termination::kFailure:
      return "failure";
  }
  return "?";
}

bool parse_optimizer(const std::string& text, OptimizerOptions* o, std::string* why) {
  if (text == "ceres") {
    o->backend = Backend::kCeres;
    return true;
  }
  if (text == "ipopt") {
    o->backend = Backend::kIpopt;
    return true;
  }
  if (text == "cmaes" || text.rfind("cmaes+nlopt:", 0) == 0) {
    // "cmaes": the whole budget; "cmaes+nlopt:<LOCAL>": global_fraction of it, then a polish.
    const std::string local = text == "cmaes" ? "" : text.substr(12);
    if (!local.empty() && (static_cast<int>(nlopt_algorithm_from_string(local.c_str())) < 0 ||
                           nlopt_is_global(local) || nlopt_needs_subsidiary(local))) {
      *why = "cmaes polish: " + quoted_input(local) +
             " is not a local NLopt algorithm (e.g. LN_BOBYQA, LD_MMA, LD_SLSQP)";
      return false;
    }
    o->backend = Backend::kCmaes;
    o->local_algorithm = local;
    return true;
  }
  if (text.rfind("nlopt:", 0) == 0) {
    const std::string a = text.substr(6);
    // nlopt_algorithm_from_string returns -1 for a name it does not know.
    if (static_cast<int>(nlopt_algorithm_from_string(a.c_str())) < 0) {
      *why = "unknown NLopt algorithm " + quoted_input(a) +
             " (e.g. LN_BOBYQA, LN_COBYLA, GN_CRS2_LM, " + "GN_ISRES, LD_SLSQP, LD_MMA)";
      return false;
    }
    o->backend = Backend::kNlopt;
    o->algorithm = a;
    return true;
  }
  *why = "unknown optimizer " + quoted_input(text) +
         " (expected nlopt:<ALGORITHM>, ceres, ipopt, cmaes or cmaes+nlopt:<LOCAL>)";
  return false;
}

bool check_compatible(const OptimizerOptions& o, const TuningProblem& p, std::string* why) {
  const std::vector<double> lo = p.lower(), hi = p.upper(), x0 = p.start();
  for (int i = 0; i < p.dimension(); ++i) {
    if (!(lo[i] <= hi[i])) {
      *why = "variable " + std::to_string(i) + ": lower bound above upper bound";
      return false;
    }
    if (((o.backend == Backend::kNlopt && nlopt_is_global(o.algorithm)) ||
         o.backend == Backend::kCmaes) &&
        !(std::isfinite(lo[i]) && std::isfinite(hi[i]))) {
      *why = "global algorithm " + o.algorithm + " needs finite bounds on every variable";
      return false;
    }
  }
  if (o.max_evaluations < 1) {
    *why = "the evaluation budget must be at least 1";
    return false;
  }
  const bool constrained = !p.constraints().empty();
  if (o.backend == Backend::kCeres) {
    if (p.num_residuals() == 0) {
      *why = "ceres needs a least-squares form of the problem";
      return false;
    }
    if (constrained) {
      *why = "ceres handles bounds only; for constraints use ipopt or nlopt:LN_COBYLA";
      return false;
    }
  }
  if (o.backend == Backend::kNlopt && constrained && !nlopt_supports_constraints(o.algorithm)) {
    *why = "nlopt:" + o.algorithm +
           " takes no constraints; use nlopt:LN_COBYLA, nlopt:GN_ISRES, nlopt:LD_SLSQP, "
           "nlopt:LD_MMA or ipopt";
    return false;
  }
  return true;
}

OptimizerResult optimize(TuningProblem& problem, const OptimizerOptions& o,
                         const RunControl& control) {
  EvaluationRecorder rec(problem, o, control);
  // The start is always evaluated first: the result is never worse than it, and an interrupt
  // that comes at once still returns a point with its cost.
  const std::vector<double> x0 = problem.start();
  rec.cost(x0.data(), nullptr);
  if (rec.should_stop()) return rec.result(rec.stop_reason(), "stopped before the back end ran");
  switch (o.backend) {
    case Backend::kNlopt:
      return run_nlopt(problem, o, rec);
    case Backend::kCeres:
      return run_ceres(problem, o, rec);
    case Backend::kIpopt:
      return run_ipopt(problem, o, rec);
    case Backend::kCmaes:
      return run_cmaes(problem, o, rec);
  }
  return rec.result(Termination::kFailure, "unknown back end");
}

void TuningProblem::cost_batch(const std::vector<std::vector<double>>& xs,
                               std::vector<double>* out) {
  out->resize(xs.size());
  for (size_t i = 0; i < xs.size(); ++i) (*out)[i] = cost(xs[i].data(), nullptr);
}

void TuningProblem::evaluate_batch(const std::vector<std::vector<double>>& xs,
                                   std::vector<double>* costs, std::vector<double>* constraints) {
  const size_t m = this->constraints().size();
  costs->resize(xs.size());
  if (constraints) constraints->assign(xs.size() * m, 0.0);
  for (size_t i = 0; i < xs.size(); ++i) {
    (*costs)[i] = cost(xs[i].data(), nullptr);
    if (m > 0 && constraints) constraint_values(xs[i].data(), constraints->data() + i * m, nullptr);
  }
}

}  // namespace quadtune
