// The batch comparison as a stream: percentiles from a bounded sketch, plants drawn
// block by block, cells that do not depend on how the batch was cut.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "gentle_scenario.hpp"
#include "quadtune/tune/comparison.hpp"
#include "quadtune/tune/quantile_sketch.hpp"

using namespace quadtune;

namespace {

// The nearest-rank q-quantile of v (Hyndman & Fan's definition 1): the ⌈q n⌉-th smallest.
double nearest_rank(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const long rank =
      std::max<long>(1, static_cast<long>(std::ceil(q * static_cast<double>(v.size()))));
  return v[static_cast<size_t>(rank - 1)];
}

}  // namespace

TEST_CASE("The quantile sketch is within 0.5 % of the exact nearest-rank quantiles",
          "[bench][stats]") {
  // 10 000 values over twelve decades (log-uniform), with exact zeros: the sketch's promise is
  // a relative error ≤ α = 0.5 % on every quantile, and 0 answered as 0.
  std::mt19937_64 rng(7);
  std::vector<double> v;
  for (int k = 0; k < 10000; ++k) {
    const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;
    v.push_back(k % 97 == 0 ? 0.0 : std::pow(10.0, -6.0 + 12.0 * u));
  }
  QuantileSketch s;
  for (double x : v) s.add(x);
  CHECK(s.count() == 10000);
  for (double q : {0.0, 0.01, 0.25, 0.5, 0.9, 0.95, 0.99, 0.999, 1.0}) {
    INFO("q = " << q);
    const double exact = nearest_rank(v, q);
    CHECK(std::abs(s.quantile(q) - exact) <= QuantileSketch::kRelativeAccuracy * exact);
  }
  CHECK(s.quantile(0.0) == 0.0);                   // the smallest value is exact
  CHECK(s.quantile(1.0) == nearest_rank(v, 1.0));  // and so is the largest
  // Counts, not sums: any order of the same values gives the same answers, bit for bit.
  std::vector<double> shuffled = v;
  std::shuffle(shuffled.begin(), shuffled.end(), rng);
  QuantileSketch t;
  for (double x : shuffled) t.add(x);
  for (double q : {0.5, 0.95, 0.99}) CHECK(t.quantile(q) == s.quantile(q));
  CHECK(std::isnan(QuantileSketch().quantile(0.5)));
}

TEST_CASE("The plant stream draws the same plants as the sample list", "[bench][robust]") {
  RobustOptions r;
  r.samples = 40;
  r.seed = 11;
  r.weak_motor = 0.2;
  const std::vector<PlantSample> list = sample_plants(r);
  PlantSampler stream(r);
  REQUIRE(stream.size() == list.size());
  for (size_t k = 0; k < list.size(); ++k) CHECK(describe(stream.next()) == describe(list[k]));
}

TEST_CASE("A comparison over several plant blocks: exact means and worst, percentiles within 0.5 %",
          "[bench][stats]") {
  ComparisonOptions o;
  o.entries = {{"pid", ControllerKind::kPid, {}, "Table 3.3"}};
  Scenario s = quadtune::testing::gentle();
  s.duration_s = 1.0;
  o.scenarios = {s};
  o.robust.samples = static_cast<int>(kComparisonBlock) + 44;  // two blocks: 256 + 45 plants
  o.robust.seed = 5;
  o.keep_runs = true;
  const ComparisonResult kept = run_comparison(o, {}, nullptr);
  REQUIRE(kept.simulations == kComparisonBlock + 45);
  REQUIRE(kept.runs.size() == kept.simulations);
  REQUIRE(kept.plants.size() == kept.simulations);
  CHECK_FALSE(kept.interrupted);
  std::vector<double> itae, rms;
  double sum = 0.0;
  for (size_t p = 0; p < kept.runs.size(); ++p) {
    REQUIRE(kept.runs[p].plant == p);
    REQUIRE_FALSE(kept.runs[p].failed);
    itae.push_back(kept.runs[p].itae);
    rms.push_back(kept.runs[p].position_rms_m);
    sum += kept.runs[p].itae;
  }
  const ComparisonCell& c = kept.cells.at(0);
  CHECK(c.runs == static_cast<int>(itae.size()));
  CHECK(c.itae.mean == sum / static_cast<double>(itae.size()));  // summed in plant order
  CHECK(c.itae.worst == *std::max_element(itae.begin(), itae.end()));
  const double a = QuantileSketch::kRelativeAccuracy;
  CHECK(std::abs(c.itae.p50 - nearest_rank(itae, 0.50)) <= a * nearest_rank(itae, 0.50));
  CHECK(std::abs(c.itae.p95 - nearest_rank(itae, 0.95)) <= a * nearest_rank(itae, 0.95));
  CHECK(std::abs(c.itae.p99 - nearest_rank(itae, 0.99)) <= a * nearest_rank(itae, 0.99));
  CHECK(std::abs(c.position_rms_m.p95 - nearest_rank(rms, 0.95)) <= a * nearest_rank(rms, 0.95));
  CHECK(c.itae.p50 < c.itae.p95);  // the spread of the plants shows

  // Without the per-run records the cells are the same, bit for bit.
  o.keep_runs = false;
  const ComparisonResult lean = run_comparison(o, {}, nullptr);
  CHECK(lean.runs.empty());
  CHECK(lean.plants.empty());
  CHECK(lean.simulations == kept.simulations);
  CHECK(lean.cells.at(0).itae.mean == c.itae.mean);
  CHECK(lean.cells.at(0).itae.p99 == c.itae.p99);
  CHECK(lean.cells.at(0).effort_voltage.mean == c.effort_voltage.mean);
}
