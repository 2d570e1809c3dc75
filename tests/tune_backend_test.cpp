// Issue 4: every optimizer back end reaches the known minimum of a small problem through the
// same TuningProblem interface, and stops on its budget.
#include <catch2/catch.hpp>
#include <cmath>

#include "quadtune/tune/optimizer.hpp"

using namespace quadtune;

namespace {

// Rosenbrock's function in least-squares form, r = (1 − x, 10 (y − x²)): J = Σ r²,
// minimum J = 0 at (1, 1) (Rosenbrock 1960; Nocedal & Wright, Numerical Optimization, ex. 2.1).
class Rosenbrock : public TuningProblem {
 public:
  int dimension() const override { return 2; }
  std::vector<double> lower() const override { return {-2.0, -2.0}; }
  std::vector<double> upper() const override { return {2.0, 2.0}; }
  std::vector<double> start() const override { return {-1.2, 1.0}; }
  double cost(const double* x, double* g) override {
    double r[2], J[4];
    residuals(x, r, J);
    if (g) {
      g[0] = 2.0 * (r[0] * J[0] + r[1] * J[2]);
      g[1] = 2.0 * (r[0] * J[1] + r[1] * J[3]);
    }
    return r[0] * r[0] + r[1] * r[1];
  }
  int num_residuals() const override { return 2; }
  void residuals(const double* x, double* r, double* J) override {
    r[0] = 1.0 - x[0];
    r[1] = 10.0 * (x[1] - x[0] * x[0]);
    if (J) J[0] = -1.0, J[1] = 0.0, J[2] = -20.0 * x[0], J[3] = 10.0;
  }
};

// min (x − 2)² + (y − 1)²  s.t.  x + y <= 2: the projection of (2, 1) on the half plane,
// (1.5, 0.5) with J = 0.5 (KKT: multiplier 1).
class ConstrainedQuadratic : public TuningProblem {
 public:
  int dimension() const override { return 2; }
  std::vector<double> lower() const override { return {-5.0, -5.0}; }
  std::vector<double> upper() const override { return {5.0, 5.0}; }
  std::vector<double> start() const override { return {0.0, 0.0}; }
  double cost(const double* x, double* g) override {
    if (g) g[0] = 2.0 * (x[0] - 2.0), g[1] = 2.0 * (x[1] - 1.0);
    return (x[0] - 2.0) * (x[0] - 2.0) + (x[1] - 1.0) * (x[1] - 1.0);
  }
  const std::vector<ConstraintSpec>& constraints() const override { return specs_; }
  void constraint_values(const double* x, double* c, double* J) override {
    c[0] = x[0] + x[1];
    if (J) J[0] = 1.0, J[1] = 1.0;
  }

 private:
  std::vector<ConstraintSpec> specs_{{"x+y", 2.0, true}};
};

OptimizerOptions options(const std::string& name, int evals = 2000) {
  OptimizerOptions o;
  std::string why;
  REQUIRE(parse_optimizer(name, &o, &why));
  o.max_evaluations = evals;
  o.relative_tolerance = 1e-10;
  o.seed = 1;
  return o;
}

}  // namespace

TEST_CASE("Every back end finds Rosenbrock's minimum at (1, 1)", "[tune][backend]") {
  for (const char* name :
       {"nlopt:LN_BOBYQA", "nlopt:LN_NELDERMEAD", "nlopt:LD_LBFGS", "nlopt:LD_SLSQP",
        "nlopt:GN_CRS2_LM", "ceres", "ipopt", "cmaes", "cmaes+nlopt:LN_BOBYQA"}) {
    Rosenbrock p;
    const OptimizerOptions o = options(name, 20000);
    std::string why;
    REQUIRE(check_compatible(o, p, &why));
    const OptimizerResult r = optimize(p, o, RunControl{});
    INFO(name << ": " << r.message << ", " << r.evaluations << " evaluations, J " << r.best_cost);
    CHECK(r.best_x[0] == Approx(1.0).margin(1e-3));
    CHECK(r.best_x[1] == Approx(1.0).margin(2e-3));
    CHECK(r.best_cost < 1e-6);
    CHECK(r.start_cost == Approx(24.2));  // J(−1.2, 1) = 2.2² + 10²·0.44²·... = 24.2 (N&W)
    CHECK(r.history.size() == static_cast<size_t>(r.evaluations));
  }
}

TEST_CASE("Constrained back ends stop on the constraint x + y <= 2 at (1.5, 0.5)",
          "[tune][backend]") {
  for (const char* name : {"ipopt", "nlopt:LN_COBYLA", "nlopt:LD_SLSQP", "nlopt:LD_MMA",
                           "nlopt:GN_ISRES", "cmaes", "cmaes+nlopt:LN_COBYLA"}) {
    ConstrainedQuadratic p;
    const OptimizerOptions o = options(name, 20000);
    std::string why;
    REQUIRE(check_compatible(o, p, &why));
    const OptimizerResult r = optimize(p, o, RunControl{});
    INFO(name << ": " << r.message << ", " << r.evaluations << " evaluations");
    // The population searches settle on the boundary to their sampling's resolution.
    const std::string n(name);
    const double tol = n == "nlopt:GN_ISRES" ? 2e-2 : n.rfind("cmaes", 0) == 0 ? 1e-3 : 1e-4;
    CHECK(r.best_x[0] == Approx(1.5).margin(tol));
    CHECK(r.best_x[1] == Approx(0.5).margin(tol));
    CHECK(r.best_cost == Approx(0.5).margin(2 * tol));
    CHECK(r.feasible);
    REQUIRE(r.best_constraints.size() == 1);
    CHECK(r.best_constraints[0] <= 2.0 + 1e-6);
  }
}

TEST_CASE("Back ends refuse what they cannot do, with the reason", "[tune][backend]") {
  ConstrainedQuadratic constrained;
  std::string why;
  CHECK_FALSE(check_compatible(options("nlopt:LN_BOBYQA"), constrained, &why));
  CHECK(why.find("LN_COBYLA") != std::string::npos);
  CHECK_FALSE(check_compatible(options("ceres"), constrained, &why));
  OptimizerOptions o;
  CHECK_FALSE(parse_optimizer("nlopt:LN_NOPE", &o, &why));
  CHECK(why.find("LN_NOPE") != std::string::npos);
  CHECK_FALSE(parse_optimizer("scipy", &o, &why));
  CHECK_FALSE(parse_optimizer("cmaes+nlopt:GN_CRS2_LM", &o, &why));  // a polish is local
  CHECK(why.find("GN_CRS2_LM") != std::string::npos);
}

TEST_CASE("The evaluation budget and an interrupt stop every back end", "[tune][backend]") {
  for (const char* name : {"nlopt:LN_BOBYQA", "nlopt:GN_CRS2_LM", "ceres", "ipopt", "cmaes"}) {
    Rosenbrock p;
    OptimizerOptions o = options(name, 12);
    const OptimizerResult r = optimize(p, o, RunControl{});
    INFO(name << ": " << r.message);
    CHECK(r.evaluations <= 12 + 2);  // Ceres and Ipopt finish the evaluation in progress
    CHECK(r.termination == Termination::kMaxEvaluations);
    CHECK(r.best_cost <= r.start_cost);
  }
  std::atomic<bool> stop{false};
  Rosenbrock p;
  RunControl control;
  control.interrupt = &stop;
  control.on_progress = [&](const Progress& pr) {
    if (pr.evaluations >= 5) stop = true;  // as SIGINT would
  };
  const OptimizerResult r = optimize(p, options("nlopt:LN_BOBYQA"), control);
  CHECK(r.termination == Termination::kInterrupted);
  CHECK(r.evaluations == 5);
  CHECK(r.best_cost <= r.start_cost);
}

TEST_CASE("A stochastic NLopt search with the same seed gives the same result", "[tune][backend]") {
  auto run = [](unsigned long seed) {
    Rosenbrock p;
    OptimizerOptions o = options("nlopt:GN_CRS2_LM", 300);
    o.seed = seed;
    return optimize(p, o, RunControl{});
  };
  const OptimizerResult a = run(1), b = run(1), c = run(2);
  CHECK(a.best_x == b.best_x);
  CHECK(a.history.size() == b.history.size());
  bool differs = a.history.size() != c.history.size();
  for (size_t i = 0; !differs && i < a.history.size(); ++i)
    differs = a.history[i].cost != c.history[i].cost;
  CHECK(differs);  // and another seed searches elsewhere
}

namespace {

// An ellipsoid of condition 10⁴ in 8 variables, f = Σ 10^(4 (i − 1)/(n − 1)) (x_i − 0.3)², minimum
// 0 at x = 0.3 (Hansen, "The CMA Evolution Strategy: A Tutorial", 2016, whose covariance
// learns exactly such scales). Counts how the back end asks for its points.
class Ellipsoid : public TuningProblem {
 public:
  int dimension() const override { return 8; }
  std::vector<double> lower() const override { return std::vector<double>(8, 0.0); }
  std::vector<double> upper() const override { return std::vector<double>(8, 1.0); }
  std::vector<double> start() const override { return std::vector<double>(8, 0.9); }
  double cost(const double* x, double*) override {
    ++single;
    double f = 0.0;
    for (int i = 0; i < 8; ++i) f += std::pow(10.0, 4.0 * i / 7.0) * (x[i] - 0.3) * (x[i] - 0.3);
    return f;
  }
  void evaluate_batch(const std::vector<std::vector<double>>& xs, std::vector<double>* costs,
                      std::vector<double>* c) override {
    ++batches;
    largest = std::max(largest, xs.size());
    sizes.push_back(xs.size());
    TuningProblem::evaluate_batch(xs, costs, c);
  }
  int single = 0, batches = 0;
  size_t largest = 0;
  std::vector<size_t> sizes;  // of each batch, in order
};

}  // namespace

TEST_CASE("CMA-ES learns an ellipsoid's scales and asks for whole generations", "[tune][backend]") {
  Ellipsoid p;
  OptimizerOptions o = options("cmaes", 6000);
  o.relative_tolerance = 1e-12;
  const OptimizerResult r = optimize(p, o, RunControl{});
  INFO(r.message << ", " << r.evaluations << " evaluations, J " << r.best_cost);
  CHECK(r.best_cost < 1e-8);
  for (double x : r.best_x) CHECK(x == Approx(0.3).margin(1e-4));
  // λ = 4 + ⌊3 ln 8⌋ = 10 points a batch (Hansen's default), the start alone before them.
  CHECK(p.largest >= 10);
  CHECK(p.batches >= (r.evaluations - 1) / static_cast<int>(p.largest));
  CHECK(p.batches > 20);
  // The same seed gives the same search; another seed another.
  Ellipsoid q, other;
  const OptimizerResult again = optimize(q, o, RunControl{});
  o.seed = 2;
  const OptimizerResult elsewhere = optimize(other, o, RunControl{});
  CHECK(again.best_x == r.best_x);
  CHECK(elsewhere.best_x != r.best_x);
}

namespace {

// Rastrigin's function on [0, 1]⁴ about 0.3, f = Σ 10 (x − 0.3)² + 1 − cos(10π (x − 0.3)):
// minimum 0 at 0.3 among local minima 0.2 apart, where a local search from 0.9 stops short.
class Rastrigin : public Ellipsoid {
 public:
  int dimension() const override { return 4; }
  std::vector<double> lower() const override { return std::vector<double>(4, 0.0); }
  std::vector<double> upper() const override { return std::vector<double>(4, 1.0); }
  std::vector<double> start() const override { return std::vector<double>(4, 0.9); }
  double cost(const double* x, double*) override {
    double f = 0.0;
    for (int i = 0; i < 4; ++i) {
      const double d = x[i] - 0.3;
      f += 10.0 * d * d + 1.0 - std::cos(10.0 * M_PI * d);
    }
    return f;
  }
};

}  // namespace

TEST_CASE("A local search's restarts run eight at once, the same on every run", "[tune][backend]") {
  auto run = [] {
    Rastrigin p;
    OptimizerOptions o = options("nlopt:LN_BOBYQA", 1500);
    o.relative_tolerance = 1e-6;
    o.perturbation = 0.3;
    const OptimizerResult r = optimize(p, o, RunControl{});
    return std::make_tuple(r, p.largest, p.batches, p.sizes);
  };
  const auto [a, largest, batches, sizes] = run();
  const auto [b, largest_b, batches_b, sizes_b] = run();
  INFO(a.message << ", J " << a.best_cost);
  CHECK(largest == 8);  // the restarts' points come eight to a batch
  CHECK(batches > 10);
  CHECK(a.best_x == b.best_x);  // threads or not, the same search
  CHECK(a.history.size() == b.history.size());
  CHECK(a.evaluations <= 1500);
  // A search that ends while budget remains is followed in its slot: the batches stay eight wide
  // until fewer than a local model's evaluations (4 per variable, 16) are left, and the lanes
  // spend the budget instead of a sequential restart after them.
  CHECK(sizes == sizes_b);
  size_t part_full = 0;
  for (size_t s : sizes) part_full += s < 8 ? s : 0;
  CHECK(part_full <= 16 + 8);
  CHECK(a.evaluations == 1500);
  // The first search stops in a local minimum (f ≈ 1 per coordinate off 0.3); the restarts
  // reach the global one.
  CHECK(a.best_cost < 1e-6);
}
