// CMA-ES back end: the covariance matrix adaptation evolution strategy, (μ/μ_w, λ) with
// weighted recombination, cumulative step-size adaptation and rank-one plus active rank-μ
// covariance updates (Hansen, "The CMA Evolution Strategy: A Tutorial", arXiv:1604.00772, 2016,
// Table 1 and eqs. (39)–(47)), restarted with a doubled population when a run stalls (IPOP-CMA-ES,
// Auger & Hansen, CEC 2005). Each generation's λ candidates are one batch of the problem
// (TuningProblem::evaluate_batch), so that they fly together in lanes, threads and ranks.
//
// The box [lower, upper] is kept by evaluating a candidate at its projection onto the box and
// ranking it with the squared distance to the box added (a candidate may sit on a bound; the
// search is pulled back when it strays). Constraints c_i <= b_i are handled by the feasibility
// rules of Deb (2000): a feasible candidate ranks before an infeasible one, feasible ones by J,
// infeasible ones by their summed violation, each scaled by max(1, |b_i|). Once the CMA-ES share
// of the budget (global_fraction) is spent, the NLopt local algorithm polishes the best point
// with the rest.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "backends.hpp"

namespace quadtune {
namespace {

// Uniform and standard normal numbers from a 64-bit Mersenne Twister with our own mappings
// (Box–Muller), the same sequence on every platform.
class NormalSource {
 public:
  explicit NormalSource(unsigned long seed) : engine_(seed) {}
  double uniform() { return (static_cast<double>(engine_() >> 11) + 0.5) * 0x1.0p-53; }
  double normal() {
    if (have_spare_) {
      have_spare_ = false;
      return spare_;
    }
    const double r = std::sqrt(-2.0 * std::log(uniform())), a = 2.0 * M_PI * uniform();
    spare_ = r * std::sin(a);
    have_spare_ = true;
    return r * std::cos(a);
  }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool have_spare_ = false;
};

// A candidate's rank key: feasible before infeasible, then J (+ box distance) or violation.
struct Ranked {
  double violation = 0.0, fitness = 0.0;
  bool operator<(const Ranked& o) const {
    if (violation > 0.0 || o.violation > 0.0)
      return violation < o.violation || (violation == o.violation && fitness < o.fitness);
    return fitness < o.fitness;
  }
};

// The strategy parameters of Hansen's Table 1 for dimension n and population lambda, with the
// negative weights of active CMA (Hansen 2016, eq. (53); Jastrebski & Arnold 2006): the μ best
// move the mean, all λ shape the covariance, the worst ones shrinking it where they lie.
struct Strategy {
  int n, lambda, mu;
  Eigen::VectorXd w;  // λ recombination weights: μ positive (sum 1), then negative
  double mu_eff, c_sigma, d_sigma, c_c, c_1, c_mu, chi_n, weight_sum;
  // `rate` multiplies Hansen's covariance learning rates c_1 and c_μ.
  Strategy(int dim, int pop, bool active, double rate) : n(dim), lambda(pop), mu(pop / 2), w(pop) {
    for (int i = 0; i < lambda; ++i) w[i] = std::log(0.5 * (lambda + 1)) - std::log(i + 1.0);
    const double pos = w.head(mu).sum();
    mu_eff = pos * pos / w.head(mu).squaredNorm();
    c_sigma = (mu_eff + 2.0) / (n + mu_eff + 5.0);
    d_sigma = 1.0 + 2.0 * std::max(0.0, std::sqrt((mu_eff - 1.0) / (n + 1.0)) - 1.0) + c_sigma;
    c_c = (4.0 + mu_eff / n) / (n + 4.0 + 2.0 * mu_eff / n);
    c_1 = std::min(0.5, rate * 2.0 / ((n + 1.3) * (n + 1.3) + mu_eff));
    c_mu = std::min(1.0 - c_1,
                    rate * 2.0 * (mu_eff - 2.0 + 1.0 / mu_eff) / ((n + 2.0) * (n + 2.0) + mu_eff));
    chi_n = std::sqrt(n) * (1.0 - 1.0 / (4.0 * n) + 1.0 / (21.0 * n * n));  // E‖N(0, I)‖
    const int m = lambda - mu;
    const Eigen::VectorXd neg = w.tail(m);
    const double neg_sum = -neg.sum();
    const double mu_eff_neg = neg_sum > 0.0 ? neg_sum * neg_sum / neg.squaredNorm() : 0.0;
    const double alpha = std::min({1.0 + c_1 / c_mu, 1.0 + 2.0 * mu_eff_neg / (mu_eff + 2.0),
                                   (1.0 - c_1 - c_mu) / (n * c_mu)});
    w.head(mu) /= pos;
    if (active && neg_sum > 0.0)
      w.tail(m) *= alpha / neg_sum;
    else
      w.tail(m).setZero();
    weight_sum = w.sum();
  }
};

// Why one CMA-ES run ended.
enum class RunEnd { kBudget, kStalled, kConverged };

}  // namespace

OptimizerResult run_cmaes(TuningProblem& p, const OptimizerOptions& o, EvaluationRecorder& rec) {
  const int n = p.dimension();
  const std::vector<double> lo = p.lower(), hi = p.upper();
  const auto& specs = p.constraints();
  const size_t m = specs.size();
  const int cma_budget = o.local_algorithm.empty()
                             ? o.max_evaluations
                             : std::max(1, static_cast<int>(o.global_fraction * o.max_evaluations));
  NormalSource random(o.seed);
  Eigen::VectorXd range(n), mean(n);
  for (int i = 0; i < n; ++i) range[i] = hi[i] - lo[i];
  const std::vector<double> x0 = p.start();
  for (int i = 0; i < n; ++i) mean[i] = (std::clamp(x0[i], lo[i], hi[i]) - lo[i]) / range[i];
  int lambda = o.population > 0 ? o.population : 4 + static_cast<int>(3.0 * std::log(n));
  // Hansen's rates learn the covariance in the order of 10 n² evaluations; a budget of a few
  // hundred per variable ends before that. The default factor raises them so that it is learnt
  // within the budget, and keeps them where the budget leaves time.
  const double rate = o.cmaes_learning_rate > 0.0
                          ? o.cmaes_learning_rate
                          : std::clamp(25.0 * n * n / std::max(1, cma_budget), 1.0, 4.0);
  std::string message;
  int runs = 0;
  // Restarts (IPOP): each with twice the population, from a uniform random point of the box.
  while (!rec.should_stop() && rec.evaluations() < cma_budget) {
    // A population larger than the budget left could not fly one generation: the memory a run
    // takes is bounded by the budget, not by how often it restarted.
    if (runs > 0 && 2 * lambda > cma_budget - rec.evaluations()) break;
    if (runs > 0) {
      lambda *= 2;
      for (int i = 0; i < n; ++i) mean[i] = random.uniform();
    }
    ++runs;
    const Strategy s(n, lambda, true, rate);
    // The search runs in the unit cube u = (x − lower) / range.
    double sigma = o.cmaes_initial_step;
    Eigen::MatrixXd C = Eigen::MatrixXd::Identity(n, n), B = C;
    Eigen::VectorXd D = Eigen::VectorXd::Ones(n), p_sigma = Eigen::VectorXd::Zero(n),
                    p_c = Eigen::VectorXd::Zero(n);
    std::vector<Eigen::VectorXd> y(static_cast<size_t>(lambda), Eigen::VectorXd(n));
    std::vector<std::vector<double>> xs(static_cast<size_t>(lambda), std::vector<double>(n));
    std::vector<double> costs, cons, box(static_cast<size_t>(lambda));
    std::vector<Ranked> key(static_cast<size_t>(lambda));
    std::vector<int> order(static_cast<size_t>(lambda));
    // Stall detection: the run's best over the last 10 + 30 n / λ generations (Hansen's
    // TolHistFun and NoEffect criteria, simplified).
    const int window = 10 + static_cast<int>(std::ceil(30.0 * n / lambda));
    std::vector<double> best_history;
    RunEnd end = RunEnd::kBudget;
    for (int g = 0; !rec.should_stop() && rec.evaluations() < cma_budget; ++g) {
      for (int k = 0; k < lambda; ++k) {
        Eigen::VectorXd z(n);
        for (int i = 0; i < n; ++i) z[i] = random.normal();
        y[k] = B * D.cwiseProduct(z);
        const Eigen::VectorXd u = mean + sigma * y[k];
        double d2 = 0.0;
        for (int i = 0; i < n; ++i) {
          const double c = std::clamp(u[i], 0.0, 1.0);
          d2 += (u[i] - c) * (u[i] - c);
          xs[k][i] = lo[i] + c * range[i];
        }
        box[k] = d2;
      }
      const std::vector<std::vector<double>> batch(
          xs.begin(), xs.begin() + std::min<long>(lambda, cma_budget - rec.evaluations()));
      const size_t got = rec.evaluate_batch(batch, &costs, &cons);
      if (got < static_cast<size_t>(lambda)) break;  // budget or interrupt: no partial update
      for (int k = 0; k < lambda; ++k) {
        double v = 0.0;
        for (size_t i = 0; i < m; ++i)
          v += std::max(0.0, constraint_violation(specs[i], cons[k * m + i])) /
               std::max(1.0, std::abs(specs[i].bound));
        key[k] = {v + (v > 0.0 ? box[k] : 0.0), costs[k] + box[k]};
      }
      std::iota(order.begin(), order.end(), 0);
      std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return key[a] < key[b]; });
      // Recombination and the evolution paths (Hansen eqs. (41)–(45)).
      Eigen::VectorXd y_w = Eigen::VectorXd::Zero(n);
      for (int i = 0; i < s.mu; ++i) y_w += s.w[i] * y[order[i]];  // the positive weights
      mean += sigma * y_w;
      const Eigen::VectorXd c_inv_half_y = B * (B.transpose() * y_w).cwiseQuotient(D);
      p_sigma = (1.0 - s.c_sigma) * p_sigma +
                std::sqrt(s.c_sigma * (2.0 - s.c_sigma) * s.mu_eff) * c_inv_half_y;
      const double ps_norm = p_sigma.norm();
      const bool h_sigma = ps_norm / std::sqrt(1.0 - std::pow(1.0 - s.c_sigma, 2.0 * (g + 1))) <
                           (1.4 + 2.0 / (n + 1.0)) * s.chi_n;
      p_c =
          (1.0 - s.c_c) * p_c + (h_sigma ? std::sqrt(s.c_c * (2.0 - s.c_c) * s.mu_eff) : 0.0) * y_w;
      // Covariance: rank-one and rank-μ updates (eq. (47)).
      // A negative weight acts on y scaled to the length n of a typical step (eq. (46)).
      Eigen::MatrixXd rank_mu = Eigen::MatrixXd::Zero(n, n);
      for (int i = 0; i < lambda; ++i) {
        const Eigen::VectorXd& yi = y[order[i]];
        double wi = s.w[i];
        if (wi == 0.0) continue;
        if (wi < 0.0) wi *= n / (B.transpose() * yi).cwiseQuotient(D).squaredNorm();
        rank_mu += wi * yi * yi.transpose();
      }
      const double lost = h_sigma ? 0.0 : s.c_c * (2.0 - s.c_c);
      C = (1.0 - s.c_1 - s.c_mu * s.weight_sum) * C + s.c_1 * (p_c * p_c.transpose() + lost * C) +
          s.c_mu * rank_mu;
      sigma *= std::exp(s.c_sigma / s.d_sigma * (ps_norm / s.chi_n - 1.0));
      C = 0.5 * (C + C.transpose());
      const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(C);
      B = eig.eigenvectors();
      D = eig.eigenvalues().cwiseMax(1e-300).cwiseSqrt();
      // Stopping rules of a run: σ too small to move any coordinate (TolX), an ill-conditioned
      // covariance, or no gain of the run's best over the window (relative_tolerance).
      const Ranked& best = key[order[0]];
      best_history.push_back(best.violation > 0.0 ? 1e300 : best.fitness);
      if (sigma * D.maxCoeff() < 1e-10 || D.maxCoeff() > 1e7 * D.minCoeff()) {
        end = RunEnd::kConverged;
        break;
      }
      if (static_cast<int>(best_history.size()) > window) {
        const double then = *std::min_element(best_history.begin(), best_history.end() - window);
        const double now = *std::min_element(best_history.end() - window, best_history.end());
        if (!(now < then - o.relative_tolerance * std::abs(then))) {
          end = RunEnd::kStalled;
          break;
        }
      }
    }
    message += (runs > 1 ? "; " : "") + std::string("run ") + std::to_string(runs) + " (λ " +
               std::to_string(lambda) + "): " +
               (end == RunEnd::kBudget    ? "budget"
                : end == RunEnd::kStalled ? "stalled"
                                          : "converged");
  }
  if (!o.local_algorithm.empty() && !rec.should_stop()) {
    std::vector<double> x = rec.best_x();
    bool converged = false;
    message += "; polish " + o.local_algorithm + ": " +
               nlopt_local_search(o.local_algorithm, p, o, rec, x, rec.remaining_evaluations(),
                                  &converged);
  }
  return rec.result(rec.should_stop() ? rec.stop_reason() : Termination::kConverged, message);
}

}  // namespace quadtune
