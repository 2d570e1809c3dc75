// Issue 4: gain tuning as a problem — its cost agrees with the simulation's own metrics, its
// exact (Jet) gradients with central differences, robust mode with its samples, and results do
// not depend on the thread count.
#include <omp.h>

#include <catch2/catch.hpp>

#include <cmath>
#include "gentle_scenario.hpp"

#include "quadtune/control/registry.hpp"
#include "quadtune/tune/gain_problem.hpp"
#include "quadtune/tune/optimizer.hpp"

using namespace quadtune;
using quadtune::testing::gentle;

namespace {

GainTuningOptions on(const std::string& scenario, ControllerKind kind = ControllerKind::kPid) {
  GainTuningOptions o;
  o.base.controller.kind = kind;
  o.scenarios = {{builtin_scenario(scenario).value(), 1.0}};
  return o;
}

}  // namespace

TEST_CASE("The tuner's J at the thesis gains is the J of quadtune-sim's metrics", "[tune]") {
  // Two code paths: the tuner's own PID flight (templated, cost terms on the fly) and
  // run_mission + QuadrotorMetrics (what quadtune-sim reports).
  for (const char* name : {"aerodrome", "helix", "adaptive-yaw"}) {
    GainTuningOptions o = on(name);
    GainProblem p(o);
    const std::vector<double> z = p.start();
    const GainEvaluation e = p.evaluate(z.data());
    Mission m = o.base;
    m.scenario = o.scenarios[0].scenario;
    const QuadrotorRun run = run_mission(m);
    const double expected = weighted_cost(cost_terms(run.metrics), o.weights);
    INFO(name);
    CHECK(e.cost == Approx(expected).epsilon(1e-9));
    CHECK(e.cases[0].final_position_error_m ==
          Approx(run.metrics.final_position_error_m).epsilon(1e-9));
    CHECK(e.cases[0].position_rms_m == Approx(run.metrics.position.rms()).epsilon(1e-9));
  }
  // And aerodrome by hand: J = ITAE/(T²/2) + yaw ITAE/(T²/2) + 1e-3 effort/T + 0.1 saturation
  // with the figures quadtune-sim prints for it (ITAE 6150 m s², T = 50 s).
  GainProblem p(on("aerodrome"));
  const GainEvaluation e = p.evaluate(p.start().data());
  CHECK(e.cases[0].terms.position_itae == Approx(6150.0 / 1250.0).epsilon(2e-3));
}

TEST_CASE("The tuner flies its start exactly as given", "[tune]") {
  // On the square-root scale a gain g becomes z = sqrt((g − lo)/(hi − lo)) and back lo + z² (hi −
  // lo), which can move g by an ulp; the start must fly the given gains (oracle: run_mission).
  GainTuningOptions o = on("aerodrome");
  o.base.gains = {{"x.kp", 0.123456789}, {"U3.kd", 4.1}, {"U2.kp", 1.7}, {"y.kd", 0.77}};
  GainProblem p(o);
  const NamedGains given = mission_gains(o.base);
  int moved = 0;  // gains the scale and back would move
  for (const auto& [name, value] : o.base.gains) {
    const GainSpec& s = given.specs()[*given.index_of(name)];
    const double z = std::sqrt((value - s.lower) / (s.upper - s.lower));
    if (s.lower + z * z * (s.upper - s.lower) != value) ++moved;
  }
  REQUIRE(moved > 0);  // the case this test is about
  const GainEvaluation e = p.evaluate(p.start().data());
  Mission m = o.base;
  m.scenario = o.scenarios[0].scenario;
  CHECK(e.cost == weighted_cost(cost_terms(run_mission(m).metrics), o.weights));
}

namespace {

// The Jet gradient of J and of two constraint quantities against central differences of the
// double evaluation (the oracle), for every gain of `kind`'s law.
void check_exact_gradient(ControllerKind kind, int gains, int informative_at_least) {
  GainTuningOptions o;
  o.base.controller.kind = kind;
  o.scenarios = {{gentle(), 1.0}};
  o.constraints = {{"max_tilt_deg", 10.0, true}, {"position_rms_m", 1.0, true}};
  GainProblem p(o);
  REQUIRE(p.exact_gradient());
  const int n = p.dimension();
  REQUIRE(n == gains);
  // Off the bounds: on the square-root scale dg/dz = 0 at a zero gain, where a one-sided
  // difference is O(h) and says nothing about the chain rule being right.
  std::vector<double> z = p.start(), g(n);
  for (double& zj : z) zj = std::max(zj, 0.1);
  const double J = p.cost(z.data(), g.data());
  CHECK(J == Approx(p.evaluate(z.data()).cost).epsilon(1e-12));  // Jet value = double value
  std::vector<double> c(2), Jc(2 * n);
  p.constraint_values(z.data(), c.data(), Jc.data());
  int informative = 0;
  for (int j = 0; j < n; ++j) {
    const double h = 1e-6;
    std::vector<double> up = z, down = z;
    up[j] += h;
    down[j] = std::max(0.0, z[j] - h);
    const double step = up[j] - down[j];
    const double fd = (p.evaluate(up.data()).cost - p.evaluate(down.data()).cost) / step;
    std::vector<double> cu(2), cd(2);
    p.constraint_values(up.data(), cu.data(), nullptr);
    p.constraint_values(down.data(), cd.data(), nullptr);
    INFO(p.free_names()[j] << ": jet " << g[j] << ", difference " << fd);
    CHECK(g[j] == Approx(fd).epsilon(1e-4).margin(1e-9));
    // The peak tilt is a maximum over the samples of the run: piecewise smooth, so the
    // difference quotient may straddle a change of the sample that holds it (1 % allowed).
    // (1e-6 deg per unit of z absolute: far below any derivative that steers the search.)
    CHECK(Jc[j] == Approx((cu[0] - cd[0]) / step).epsilon(1e-2).margin(1e-6));
    CHECK(Jc[n + j] == Approx((cu[1] - cd[1]) / step).epsilon(1e-4).margin(1e-9));
    if (std::abs(fd) > 1e-8) ++informative;
  }
  CHECK(informative >= informative_at_least);
}

}  // namespace

// Every quadrotor law is one template over the scalar: the PID's 18 gains, backstepping's 12,
// adaptive backstepping's 12 design + 4 adaptation gains, px4's 20 tuned gains, and any law of
// the list, are differentiated exactly. At least three in four gains move J measurably on the
// gentle scenario (the PID: 16 of 18, its x and y integral gains start at 0; adaptive: 14 of 16).
TEST_CASE("Exact gradients of J equal central differences for every law", "[tune][autodiff]") {
  for (const LawEntry* law : quadrotor_laws()) {
    int n = 0;  // the gains the tuner moves (a px4 rate limit, with equal bounds, is held)
    const NamedGains defaults = law->default_gains();
    for (const GainSpec& s : defaults.specs()) n += s.lower < s.upper;
    INFO(law->name);
    check_exact_gradient(law->controller, n, (3 * n + 3) / 4);
  }
}

TEST_CASE("Residual Jacobians equal central differences, and Σr² approximates the ISE",
          "[tune][autodiff]") {
  GainTuningOptions o;
  o.scenarios = {{gentle(), 1.0}};
  o.free = {"x.kp", "x.kd", "U3.kp", "U4.kd"};
  o.weights.position_itae = 1.0;  // residuals weigh position by the sum of position weights
  o.weights.yaw_itae = 0.0;
  o.residual_interval_s = 0.001;  // every step: Σr² is then the left-rectangle ISE / T exactly
  GainProblem p(o);
  const int n = p.dimension(), m = p.num_residuals();
  REQUIRE(m == 3000 * 4);
  std::vector<double> z = p.start(), r(m), J(static_cast<size_t>(m) * n);
  p.residuals(z.data(), r.data(), J.data());
  double sum = 0.0;
  for (double v : r) sum += v * v;
  CHECK(sum == Approx(p.evaluate(z.data()).cases[0].terms.position_ise).epsilon(1e-9));
  for (int j = 0; j < n; ++j) {
    std::vector<double> up = z, down = z, ru(m), rd(m);
    up[j] += 1e-6;
    down[j] -= 1e-6;
    p.residuals(up.data(), ru.data(), nullptr);
    p.residuals(down.data(), rd.data(), nullptr);
    double worst = 0.0, scale = 0.0;
    for (int k = 0; k < m; ++k) {
      const double fd = (ru[k] - rd[k]) / 2e-6;
      worst = std::max(worst, std::abs(J[static_cast<size_t>(k) * n + j] - fd));
      scale = std::max(scale, std::abs(fd));
    }
    INFO(p.free_names()[j] << ": worst difference " << worst << " of " << scale);
    CHECK(scale > 0.0);
    CHECK(worst <= 1e-5 * scale);
  }
}

TEST_CASE("Robust mode flies every sampled plant and reports the worst case", "[tune][robust]") {
  GainTuningOptions o = on("helix");
  o.robust.samples = 4;
  o.robust.seed = 7;
  o.robust.weak_motor = 0.2;
  GainProblem nominal_only(on("helix"));
  GainProblem p(o);
  const std::vector<double> z = p.start();
  const GainEvaluation e = p.evaluate(z.data());
  REQUIRE(e.cases.size() == 5);
  CHECK(e.cases[0].cost == Approx(nominal_only.evaluate(z.data()).cost).epsilon(1e-12));
  double worst = 0.0, mean = 0.0;
  for (const CaseResult& c : e.cases) worst = std::max(worst, c.cost), mean += c.cost / 5.0;
  CHECK(e.scenario_worst[0] == worst);
  CHECK(e.scenario_mean[0] == Approx(mean).epsilon(1e-12));
  CHECK(e.cost == Approx(mean).epsilon(1e-12));  // the default aggregate is the mean
  for (size_t k = 1; k < 5; ++k) CHECK(e.cases[k].cost != e.cases[0].cost);  // plants differ
  o.robust.aggregate = RobustAggregate::kWorst;
  GainProblem pw(o);
  CHECK(pw.evaluate(z.data()).cost == worst);
  // Samples: factors within their spreads, the weakened motor at 80 %.
  for (size_t k = 1; k < p.plants().size(); ++k) {
    const PlantSample& s = p.plants()[k];
    CHECK(std::abs(s.mass_scale - 1.0) <= 0.2);
    for (const auto& [name, f] : s.scale) CHECK(std::abs(f - 1.0) <= 0.3);
    CHECK(s.weak_motor >= 0);
    CHECK(s.weak_motor_efficiency == Approx(0.8));
  }
}

TEST_CASE("The same seed gives the same tuning on 1 and 2 threads", "[tune][threads]") {
  GainTuningOptions o = on("helix");
  o.robust.samples = 3;
  o.robust.seed = 3;
  o.free = {"x.kp", "x.kd", "y.kp", "y.kd"};
  auto tune = [&](int threads) {
    omp_set_num_threads(threads);
    GainProblem p(o);
    OptimizerOptions opt;
    opt.max_evaluations = 25;
    const OptimizerResult r = optimize(p, opt, RunControl{});
    std::vector<double> batch;
    p.cost_batch({p.start(), r.best_x}, &batch);
    return std::make_tuple(r.best_x, r.best_cost, batch);
  };
  const auto one = tune(1);
  const auto two = tune(2);
  omp_set_num_threads(omp_get_num_procs());
  CHECK(std::get<0>(one) == std::get<0>(two));  // bit for bit
  CHECK(std::get<1>(one) == std::get<1>(two));
  CHECK(std::get<2>(one) == std::get<2>(two));
  CHECK(std::get<2>(one)[1] == std::get<1>(one));
}

TEST_CASE("Bad tuning problems are refused with the reason", "[tune]") {
  std::string why;
  GainTuningOptions o = on("aerodrome");
  o.free = {"x.kp", "x.nope"};
  CHECK_FALSE(validate(o, &why));
  CHECK(why.find("x.nope") != std::string::npos);
  o = on("aerodrome");
  o.bounds = {{"x.kp", 0.5, 0.1}};
  CHECK_FALSE(validate(o, &why));
  o.bounds = {{"x.kp", 0.5, 1.0}};  // the start 0.07 lies outside
  CHECK_FALSE(validate(o, &why));
  CHECK(why.find("outside") != std::string::npos);
  o = on("mrac-sine");
  CHECK_FALSE(validate(o, &why));
  o = on("aerodrome");
  o.constraints = {{"phase_margin", 45.0, false}};
  CHECK_FALSE(validate(o, &why));
  o = on("aerodrome");
  o.robust.mass = 1.5;
  CHECK_FALSE(validate(o, &why));
  CHECK(validate(on("aerodrome"), &why));
}
