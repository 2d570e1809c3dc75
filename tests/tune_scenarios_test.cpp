// Issue 10: tuning on several scenarios (costs normalised by their start values, mean or worst
// over the scenarios) and validation on scenarios not tuned on. The oracle for the combined J
// is each scenario's own single-scenario problem, evaluated separately.
#include <catch2/catch.hpp>

#include <cmath>

#include "gentle_scenario.hpp"
#include "quadtune/tune/default_tuning.hpp"
#include "quadtune/tune/gain_problem.hpp"
#include "quadtune/tune/validation.hpp"

using namespace quadtune;
using quadtune::testing::gentle;

namespace {

Scenario short_helix() {
  Scenario s = builtin_scenario("helix").value();
  s.duration_s = 4.0;
  return s;
}

// J of one scenario alone at z (plain scaling: the scenario's own units).
double alone(const Scenario& s, double weight, const std::vector<double>& z) {
  GainTuningOptions o;
  o.scenarios = {{s, weight}};
  GainProblem p(o);
  return p.evaluate(z.data()).cost;
}

}  // namespace

TEST_CASE("Several scenarios are normalised by their start costs and combined by mean or worst",
          "[tune][scenarios]") {
  GainTuningOptions o;
  o.scenarios = {{gentle(), 1.0}, {short_helix(), 3.0}};
  o.scenario_aggregate = RobustAggregate::kMean;
  GainProblem mean(o);
  REQUIRE(mean.normalised());  // auto: more than one scenario
  const std::vector<double> z0 = mean.start();
  std::vector<double> z = z0;
  z[0] = std::min(1.0, z[0] + 0.05);   // x.kp up
  z[12] = std::max(0.0, z[12] - 0.1);  // U3.kp (Table 3.3 0.5) down
  const double a0 = alone(gentle(), 1.0, z0), b0 = alone(short_helix(), 1.0, z0);
  const double a = alone(gentle(), 1.0, z), b = alone(short_helix(), 1.0, z);
  CHECK(mean.scenario_scale(0) == Approx(a0).epsilon(1e-12));
  CHECK(mean.scenario_scale(1) == Approx(b0).epsilon(1e-12));
  // J = 1 at the start; elsewhere the weighted mean of the relative costs.
  CHECK(mean.evaluate(z0.data()).cost == Approx(1.0).epsilon(1e-12));
  CHECK(mean.evaluate(z.data()).cost == Approx((1.0 * a / a0 + 3.0 * b / b0) / 4.0).epsilon(1e-12));
  // Worst: the largest weighted relative cost.
  o.scenario_aggregate = RobustAggregate::kWorst;
  GainProblem worst(o);
  CHECK(worst.evaluate(z.data()).cost ==
        Approx(std::max(1.0 * a / a0, 3.0 * b / b0)).epsilon(1e-12));
  // No normalisation: today's weighted sum in the scenarios' own units.
  o.scenario_aggregate = RobustAggregate::kMean;
  o.scaling = ScenarioScaling::kNone;
  GainProblem plain(o);
  CHECK_FALSE(plain.normalised());
  CHECK(plain.evaluate(z.data()).cost == Approx(1.0 * a + 3.0 * b).epsilon(1e-12));
  // The Jet gradient of the normalised mean is the weighted mean of the scenarios' gradients
  // scaled by their start costs (checked against central differences of J).
  std::vector<double> g(z.size());
  mean.cost(z.data(), g.data());
  for (size_t j : {size_t{0}, size_t{12}}) {
    std::vector<double> up = z, down = z;
    up[j] += 1e-6;
    down[j] -= 1e-6;
    const double fd = (mean.evaluate(up.data()).cost - mean.evaluate(down.data()).cost) / 2e-6;
    INFO(mean.free_names()[j]);
    CHECK(g[j] == Approx(fd).epsilon(1e-4));
  }
}

TEST_CASE("Validation flags gains that track worse than the start, and only those",
          "[tune][validation]") {
  GainTuningOptions o;
  o.scenarios = {{gentle(), 1.0}};
  GainProblem p(o);
  const NamedGains start = p.start_gains();
  // The same gains: no regression anywhere.
  const std::vector<Scenario> val = {short_helix()};
  const auto same = validate_gains(o.base, p.plants(), val, start, start);
  REQUIRE(same.size() == 1);
  REQUIRE(same[0].flights.size() == 1);
  CHECK_FALSE(any_regressed(same));
  CHECK(same[0].flights[0].best.metrics.position.itae ==
        same[0].flights[0].initial.metrics.position.itae);
  // Halving the x and y position gains slows the horizontal loops: the helix's ITAE rises.
  NamedGains slow = start;
  slow.set("x.kp", 0.5 * start.get("x.kp"));
  slow.set("y.kp", 0.5 * start.get("y.kp"));
  const auto worse = validate_gains(o.base, p.plants(), val, start, slow);
  CHECK(any_regressed(worse));
  CHECK(worse[0].flights[0].why.find("position ITAE") != std::string::npos);
  CHECK(worse[0].flights[0].best.metrics.position.itae >
        worse[0].flights[0].initial.metrics.position.itae);
  // Swapped roles: the start is the slow set, the tuned one Table 3.3 — an improvement.
  CHECK_FALSE(any_regressed(validate_gains(o.base, p.plants(), val, slow, start)));
}

TEST_CASE("The default validation set is every thesis quadrotor scenario not trained on",
          "[tune][validation]") {
  CHECK(default_validation_scenarios(default_training_scenarios()) ==
        std::vector<std::string>{"helix-climb", "adaptive-altitude"});
  CHECK(default_validation_scenarios({"aerodrome"}) ==
        std::vector<std::string>{"helix", "helix-climb", "adaptive-yaw", "adaptive-altitude"});
  // Limits: tilt, and PM and GM on each of the six loops; a user bound on the same quantity
  // and sense replaces the default one.
  const auto limits = default_limits();
  CHECK(limits.size() == 13);
  const auto merged = merge_constraints(limits, {{"x.phase_margin_deg", 45.0, false}});
  CHECK(merged.size() == 13);
  CHECK(merged.back().bound == 45.0);
}
