// NLopt back end: any algorithm by name; a global algorithm spends global_fraction of the
// budget and the local algorithm polishes its best with the rest.
#include <algorithm>
#include <cmath>
#include <nlopt.hpp>
#include <random>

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
  nlopt::opt opt = nlopt_configured(algorithm, p, o, max_evals);
  const std::vector<double> lo = p.lower(), hi = p.upper();
  Context ctx{&p, &rec, {}};
  opt.set_min_objective(objective, &ctx);
  const size_t m = p.constraints().size();
  if (m > 0) opt.add_inequality_mconstraint(constraints, &ctx, std::vector<double>(m, 1e-8));
  if (o.max_time_s > 0.0) opt.set_maxtime(std::max(1e-3, o.max_time_s - rec.elapsed_s()));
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

constexpr int kAuglagRound = 150;  // evaluations per round of NLopt's AUGLAG
// Perturbed restarts flown at once: a lane group's worth of candidates.
constexpr int kLockstepSearches = 8;

// Uniform numbers in [0, 1) from a 64-bit Mersenne Twister with our own mapping (the same
// sequence on every platform, unlike std::uniform_real_distribution).
class SearchRandom {
 public:
  explicit SearchRandom(unsigned long seed) : engine_(seed) {}
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

 private:
  std::mt19937_64 engine_;
};

// A random point within ±perturbation of each range around x, clamped to the bounds.
std::vector<double> perturbed(std::vector<double> x, const std::vector<double>& lo,
                              const std::vector<double>& hi, double perturbation,
                              SearchRandom& random) {
  for (size_t i = 0; i < x.size(); ++i) {
    const double kick = perturbation * (hi[i] - lo[i]) * (2.0 * random.uniform() - 1.0);
    x[i] = std::clamp(x[i] + kick, lo[i], hi[i]);
  }
  return x;
}

}  // namespace

nlopt::opt nlopt_configured(const std::string& algorithm, const TuningProblem& p,
                            const OptimizerOptions& o, int max_evals) {
  const unsigned n = static_cast<unsigned>(p.dimension());
  nlopt::opt opt(algorithm.c_str(), n);
  const std::vector<double> lo = p.lower(), hi = p.upper();
  opt.set_lower_bounds(lo);
  opt.set_upper_bounds(hi);
  if (nlopt_needs_subsidiary(algorithm)) {
    const bool constrained = !p.constraints().empty();
    nlopt::opt local(nlopt_subsidiary(algorithm, o.local_algorithm, constrained).c_str(), n);
    local.set_xtol_rel(o.relative_tolerance);
    local.set_ftol_rel(o.relative_tolerance);
    opt.set_local_optimizer(local);
  }
  opt.set_maxeval(std::max(1, max_evals));
  opt.set_xtol_rel(o.relative_tolerance);
  opt.set_ftol_rel(o.relative_tolerance);
  std::vector<double> step(n);
  for (unsigned i = 0; i < n; ++i) step[i] = std::max(1e-12, o.initial_step * (hi[i] - lo[i]));
  opt.set_initial_step(step);
  return opt;
}

std::string nlopt_local_search(const std::string& algorithm, TuningProblem& p,
                               const OptimizerOptions& o, EvaluationRecorder& rec,
                               std::vector<double>& x, int max_evals, bool* converged) {
  const std::string a =
      !p.constraints().empty() && !nlopt_supports_constraints(algorithm) ? "LN_COBYLA" : algorithm;
  return run_one(a, p, o, rec, x, max_evals, converged);
}

bool nlopt_is_global(const std::string& a) {
  return a.rfind("GN_", 0) == 0 || a.rfind("GD_", 0) == 0 || a.rfind("G_MLSL", 0) == 0;
}

bool nlopt_needs_subsidiary(const std::string& a) {
  return a.find("MLSL") != std::string::npos || a.find("AUGLAG") != std::string::npos;
}

std::string nlopt_subsidiary(const std::string& a, const std::string& local, bool constrained) {
  const bool gradient = nlopt_uses_gradient(a);
  // An _EQ form leaves the inequality constraints to its subsidiary.
  if (constrained && a.find("_EQ") != std::string::npos) return gradient ? "LD_MMA" : "LN_COBYLA";
  const std::string prefix = gradient ? "LD_" : "LN_";
  if (local.rfind(prefix, 0) == 0 && !nlopt_needs_subsidiary(local)) return local;
  return gradient ? "LD_MMA" : "LN_BOBYQA";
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
  // The local search that follows: the algorithm itself, or the polish of a global search (a
  // constrained problem needs a constrained polish).
  std::string local = global ? o.local_algorithm : o.algorithm;
  if (global && !p.constraints().empty() && !nlopt_supports_constraints(local)) local = "LN_COBYLA";
  // NLopt's augmented Lagrangian stalls once its penalty has grown (measured on the default
  // problem: no gain in 400 evaluations after its first 200); it runs in rounds of
  // kAuglagRound evaluations instead, each from the best point with fresh multipliers.
  const bool rounds = local.rfind("AUGLAG", 0) == 0;
  auto budget = [&](int left) { return rounds ? std::min(left, kAuglagRound) : left; };
  std::string message = run_one(o.algorithm, p, o, rec, x,
                                global ? global_budget : budget(global_budget), &converged);
  if (global && !rec.should_stop() && !local.empty()) {
    x = rec.best_x();
    message += "; polish " + local + ": " +
               run_one(local, p, o, rec, x, budget(rec.remaining_evaluations()), &converged);
  }
  if (rounds) converged = true;
  // A local search that converged on this rugged landscape (saturations, clamps) often improves
  // again when restarted with a fresh trust region at its best point. While budget remains:
  // restart from the best point; once a restart gains nothing, restart from a random point
  // near the best (±perturbation of each range, seeded) — an iterated local search that spends
  // the whole budget and never loses the best point (the recorder keeps it).
  SearchRandom random(o.seed);
  const std::vector<double> lo = p.lower(), hi = p.upper();
  int restarts = 0, kicked = 0;
  bool gained = true, budget_spent = false;
  while (!local.empty() && converged && !rec.should_stop()) {
    if (!gained && !(o.perturbation > 0.0)) break;  // converged, and no perturbed restarts asked
    if (rec.remaining_evaluations() <= 2 * p.dimension()) {  // less than a local model needs
      budget_spent = true;
      break;
    }
    x = rec.best_x();
    const double cost_before = rec.best_cost();
    // A derivative-free search restarts kLockstepSearches at once, their points evaluated
    // together: from the best point and (or, once that gains nothing, only) from points
    // perturbed around it, while the budget gives each what a local model needs.
    const int together = std::min<int>(
        kLockstepSearches, rec.remaining_evaluations() / std::max(1, 4 * p.dimension()));
    if (together > 1 && !nlopt_uses_gradient(local)) {
      std::vector<std::vector<double>> starts;
      for (int k = 0; k < together; ++k)
        starts.push_back(k == 0 && gained ? x : perturbed(x, lo, hi, o.perturbation, random));
      kicked += gained ? together - 1 : together;
      ++restarts;
      // A search that ends while a model's worth of budget remains is followed in its slot by
      // one from a point perturbed around the best so far, each slot's starts drawn from their
      // own stream, so that the lanes stay full instead of the budget going to a sequential
      // restart afterwards.
      const int model = 4 * p.dimension();
      const LockstepRefill refill = [&](size_t slot, int count, std::vector<double>* start,
                                        int* max_evals) {
        const int left = rec.remaining_evaluations();
        if (rec.should_stop() || left < model || !(o.perturbation > 0.0)) return false;
        SearchRandom stream(o.seed ^ (0x9E3779B97F4A7C15ull * (slot * 4096 + count + 1)));
        *start = perturbed(rec.best_x(), lo, hi, o.perturbation, stream);
        *max_evals = budget(std::max(model, left / together));
        return true;
      };
      const std::string again = nlopt_lockstep_search(
          local, p, o, rec, starts, budget(rec.remaining_evaluations() / together), refill);
      converged = true;
      gained = rec.best_cost() < cost_before - o.relative_tolerance * std::abs(cost_before);
      if (restarts <= 2) message += "; restart " + std::to_string(restarts) + ": " + again;
      continue;
    }
    if (!gained) {
      x = perturbed(std::move(x), lo, hi, o.perturbation, random);
      ++kicked;
    }
    ++restarts;
    const std::string again =
        run_one(local, p, o, rec, x, budget(rec.remaining_evaluations()), &converged);
    if (rounds) converged = true;
    gained = rec.best_cost() < cost_before - o.relative_tolerance * std::abs(cost_before);
    if (restarts <= 2 || !converged)
      message += "; restart " + std::to_string(restarts) + ": " + again;
  }
  if (restarts > 0)
    message += "; " + std::to_string(restarts) + " restart(s), " + std::to_string(kicked) +
               " from perturbed points";
  if (budget_spent)
    message += "; " + std::to_string(rec.remaining_evaluations()) +
               " evaluation(s) left, fewer than a restart needs";
  const Termination t = rec.should_stop() ? rec.stop_reason()
                        : budget_spent    ? Termination::kMaxEvaluations
                        : converged       ? Termination::kConverged
                        : message.find("MAXEVAL") != std::string::npos
                            ? Termination::kMaxEvaluations
                        : message.find("MAXTIME") != std::string::npos ? Termination::kMaxTime
                                                                       : Termination::kFailure;
  return rec.result(t, message);
}

}  // namespace quadtune
