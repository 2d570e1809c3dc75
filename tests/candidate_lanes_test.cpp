// Candidates in lanes: a batch of gain sets, crossed with the sampled plants, flies in the
// ensemble lanes, and every candidate's cost and constraint values are the same bits whatever
// it is flown with (another batch, alone, 1 or 2 threads), and equal to the scalar kernel's to
// rounding (oracle: GainProblem::evaluate, one candidate in the scalar kernel; the lanes differ
// only by libmvec's sin and cos, within 4 ulp: tests/ensemble_kernel_test.cpp).
#include <omp.h>

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "gentle_scenario.hpp"
#include "quadtune/control/registry.hpp"
#include "quadtune/model/vehicle_presets.hpp"
#include "quadtune/tune/default_tuning.hpp"
#include "quadtune/tune/gain_problem.hpp"
#include "quadtune/tune/margin_constraints.hpp"

using namespace quadtune;

namespace {

// Candidates around the start: uniform in ±0.2 of each scaled coordinate (clamped to [0, 1]).
std::vector<std::vector<double>> candidates_near(const GainProblem& p, int count, unsigned seed) {
  std::mt19937_64 engine(seed);
  std::vector<std::vector<double>> out;
  for (int c = 0; c < count; ++c) {
    std::vector<double> z = p.start();
    for (double& v : z)
      v = std::clamp(v + 0.4 * (static_cast<double>(engine() >> 11) * 0x1.0p-53 - 0.5), 0.0, 1.0);
    out.push_back(z);
  }
  return out;
}

}  // namespace

TEST_CASE("Every law's candidates fly in lanes as each flies alone, bit for bit", "[tune][lanes]") {
  for (const LawEntry* law : quadrotor_laws()) {
    INFO(law->name);
    GainTuningOptions o;
    o.base.controller.kind = law->controller;
    if (law->name == "px4-multicopter") o.base.vehicle = *vehicle_preset("x500");
    o.scenarios = {{quadtune::testing::gentle(), 1.0}};
    o.robust.samples = 2;  // nominal + 2 plants: 3 × 5 candidates = 15 flights, two groups
    o.robust.seed = 7;
    GainProblem p(o);
    const std::vector<std::vector<double>> zs = candidates_near(p, 5, 11);
    std::vector<double> together, alone(zs.size()), c;
    p.evaluate_batch(zs, &together, &c);
    for (size_t i = 0; i < zs.size(); ++i) {
      std::vector<double> one;
      p.evaluate_batch({zs[i]}, &one, &c);
      alone[i] = one[0];
    }
    CHECK(together == alone);
    // Reversed order: each candidate rides another lane with other companions.
    std::vector<std::vector<double>> reversed(zs.rbegin(), zs.rend());
    std::vector<double> back;
    p.evaluate_batch(reversed, &back, &c);
    std::reverse(back.begin(), back.end());
    CHECK(back == together);
    for (size_t i = 0; i < zs.size(); ++i)
      CHECK(together[i] == Approx(p.evaluate(zs[i].data()).cost).epsilon(1e-11));
  }
}

TEST_CASE("Candidates that differ in a parameter a law reads per lane fly as alone",
          "[tune][lanes]") {
  // px4's yaw weight and yaw-torque corner enter lane by lane (a step of the filter from its
  // corner): free them, and a batch still equals each candidate alone.
  GainTuningOptions o;
  REQUIRE(parse_controller_name("px4", &o.base.controller.kind));
  o.base.vehicle = *vehicle_preset("x500");
  o.scenarios = {{quadtune::testing::gentle(), 1.0}};
  o.bounds = {{"MC_YAW_WEIGHT", 0.0, 1.0}, {"MC_YAW_TQ_CUTOFF", 0.0, 10.0}};
  o.free = {"MC_YAW_WEIGHT", "MC_YAW_TQ_CUTOFF", "MC_YAW_P"};
  GainProblem p(o);
  const std::vector<std::vector<double>> zs = {
      {0.0, 0.0, 0.5}, {0.3, 0.9, 0.5}, {1.0, 0.5, 0.2}, {0.005, 0.2, 0.7}};
  std::vector<double> together, c;
  p.evaluate_batch(zs, &together, &c);
  for (size_t i = 0; i < zs.size(); ++i) {
    std::vector<double> one;
    p.evaluate_batch({zs[i]}, &one, &c);
    CHECK(one[0] == together[i]);
    CHECK(together[i] == Approx(p.evaluate(zs[i].data()).cost).epsilon(1e-11));
  }
}

TEST_CASE("A batch's costs and limits do not depend on the thread count", "[tune][lanes]") {
  // The default limits (tilt and 12 margins) with the batch: the margins come from the linear
  // analysis of each candidate, the tilt from its flight.
  GainTuningOptions o;
  o.scenarios = {{builtin_scenario("helix").value(), 1.0}};
  o.constraints = default_limits(35.0);
  auto run = [&](int threads) {
    omp_set_num_threads(threads);
    GainProblem p(o);
    const std::vector<std::vector<double>> zs = candidates_near(p, 9, 5);
    std::vector<double> costs, c;
    p.evaluate_batch(zs, &costs, &c);
    return std::make_pair(costs, c);
  };
  const auto one = run(1), two = run(2);
  omp_set_num_threads(omp_get_num_procs());
  CHECK(one.first == two.first);
  CHECK(one.second == two.second);
  // And each row is what one evaluation of the candidate gives (scalar kernel: to rounding).
  GainProblem p(o);
  const std::vector<std::vector<double>> zs = candidates_near(p, 9, 5);
  const size_t m = o.constraints.size();
  for (size_t i = 0; i < zs.size(); i += 4) {
    std::vector<double> c(m);
    p.constraint_values(zs[i].data(), c.data(), nullptr);
    for (size_t k = 0; k < m; ++k) {
      INFO(o.constraints[k].name);
      CHECK(one.second[i * m + k] == Approx(c[k]).epsilon(1e-9).margin(1e-9));
    }
  }
}

TEST_CASE("Margins analysed beside the flights are the analysis alone, bit for bit",
          "[tune][lanes]") {
  // One process analyses the margin limits in the flights' parallel schedule, for one point
  // (constraint_values after its flight) and for a batch; the oracle is the analysis with no
  // flight at all (margin_values on a fresh problem), which must give the same bits.
  GainTuningOptions o;
  o.scenarios = {{builtin_scenario("helix").value(), 1.0}};
  o.constraints = default_limits(35.0);
  o.robust.samples = 1;  // two plants: the worst binds
  const size_t m = o.constraints.size();
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    GainProblem flown(o), alone(o);
    const std::vector<std::vector<double>> zs = candidates_near(flown, 3, 11);
    std::vector<double> costs, batch;
    flown.evaluate_batch(zs, &costs, &batch);
    for (size_t i = 0; i < zs.size(); ++i) {
      std::vector<double> c(m);
      flown.cost(zs[i].data(), nullptr);
      flown.constraint_values(zs[i].data(), c.data(), nullptr);
      const std::vector<double> oracle = alone.margin_values(zs[i].data());
      for (size_t k = 1; k < m; ++k) {  // 0 is the peak tilt, from the flight
        INFO(o.constraints[k].name << " candidate " << i << " threads " << threads);
        CHECK(std::isfinite(oracle[k]));
        CHECK(c[k] == oracle[k]);
        CHECK(batch[i * m + k] == oracle[k]);
      }
    }
  }
  omp_set_num_threads(omp_get_num_procs());
}

TEST_CASE("The margin limits read the report's analysis, disk margins included when limited",
          "[tune][lanes]") {
  // The limits' analyses skip the disk margins unless a limit reads one; every value a limit
  // reads must still be the full analysis's (the report's: GainProblem::analyze) bit for bit.
  GainTuningOptions o;
  o.scenarios = {{builtin_scenario("helix").value(), 1.0}};
  o.constraints = default_limits(35.0);
  for (bool disk : {false, true}) {
    if (disk) o.constraints.push_back({"roll.disk_margin_alpha", 0.2, false});
    GainProblem p(o);
    const std::vector<std::vector<double>> zs = candidates_near(p, 8, 7);
    int stable = 0;  // an unstable closed loop has every margin 0: the values must differ
    for (const std::vector<double>& z : zs) {
      const std::vector<double> v = p.margin_values(z.data());
      const LoopAnalysis full = p.analyze(z.data());
      stable += full.stable ? 1 : 0;
      for (size_t k = 1; k < o.constraints.size(); ++k) {  // 0 is the peak tilt
        MarginQuantity q;
        REQUIRE(parse_margin_quantity(o.constraints[k].name, &q));
        INFO(o.constraints[k].name);
        CHECK(std::isfinite(v[k]));
        CHECK(v[k] == margin_value(full, q));
      }
    }
    CHECK(stable >= 2);
  }
}
