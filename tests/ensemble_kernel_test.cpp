// The ensemble kernels: a portable build flies groups of plants in the widest lane
// kernel its processor runs (4 lanes with AVX2, 8 with AVX-512: lib/isa_objects/), so every
// kernel available here must give each plant what its own scalar mission gives. The oracle is
// run_mission, the path quadtune-sim takes, plant by plant; the kernels round every operation as
// the portable build does, and only libmvec's sin, cos and asin of their width differ (4 ulp),
// so the 1e-9 relative bound has a wide margin.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "gentle_scenario.hpp"
#include "quadtune/sim/ensemble_mission.hpp"
#include "quadtune/sim/mission.hpp"
#include "quadtune/simd/lane_math.hpp"
#include "quadtune/tune/cost_terms.hpp"
#include "quadtune/tune/plant_sampling.hpp"

using namespace quadtune;

namespace {

bool close(double a, double b, double rel = 1e-9) {
  return std::abs(a - b) <= rel * std::max({std::abs(a), std::abs(b), 1e-300});
}

// `count` missions of law `kind` on 10 s of the gentle manoeuvre, each on its own sampled plant
// (seed 11: mass, inertias, drag, lift ±10–30 %). Its sines on x, y and yaw keep the clamps and
// the allocation inactive but for 3 ms of the PID's start on one plant: in saturation a last-bit
// difference (libmvec's, or FMA contraction's in a native build) can move a switching instant by
// a step (README, Known limitations), and aerodrome's steps saturate every plant.
std::vector<Mission> sampled_missions(ControllerKind kind, int count) {
  RobustOptions r;
  r.samples = count - 1;
  r.seed = 11;
  const std::vector<PlantSample> plants = sample_plants(r);
  Scenario s = testing::gentle();
  s.duration_s = 10.0;
  std::vector<Mission> out;
  for (const PlantSample& p : plants) {
    Mission m;
    m.controller.kind = kind;
    m.scenario = perturbed(s, p);
    out.push_back(m);
  }
  return out;
}

}  // namespace

TEST_CASE("The ensemble kernels: the widest first, the build's own lanes last", "[ensemble]") {
  const std::vector<std::string> isas = ensemble_kernel_isas();
  REQUIRE(!isas.empty());
  CHECK(isas.back() == "portable");
  CHECK(ensemble_lanes("portable") == kLaneWidth);
  CHECK(ensemble_lanes() == ensemble_lanes(isas.front()));
  CHECK(ensemble_lanes("no-such-isa") == 0);
  for (size_t k = 1; k < isas.size(); ++k)
    CHECK(ensemble_lanes(isas[k - 1]) > ensemble_lanes(isas[k]));
  // x86-64-v3 is AVX2 (four doubles a register), x86-64-v4 AVX-512 (eight).
  for (const std::string& isa : isas) {
    INFO(isa);
    if (isa == "x86-64-v3") CHECK(ensemble_lanes(isa) == 4);
    if (isa == "x86-64-v4") CHECK(ensemble_lanes(isa) == 8);
  }
  CHECK_THROWS_AS(fly_in_lanes_with("no-such-isa", sampled_missions(ControllerKind::kPid, 2),
                                    default_gains(ControllerKind::kPid)),
                  std::invalid_argument);
  const std::vector<Mission> too_many = sampled_missions(ControllerKind::kPid, kEnsembleGroup + 1);
  CHECK_THROWS_AS(fly_in_lanes(too_many, default_gains(ControllerKind::kPid)),
                  std::invalid_argument);
}

TEST_CASE("Every ensemble kernel flies each plant as its own scalar mission", "[ensemble]") {
  for (ControllerKind kind : {ControllerKind::kPid, ControllerKind::kBackstepping}) {
    for (const std::string& isa : ensemble_kernel_isas()) {
      const int lanes = ensemble_lanes(isa);
      INFO(isa << ", " << lanes << " lanes, law " << static_cast<int>(kind));
      // One short of a group: the eight-lane kernel leaves a lane unused, the four-lane one
      // flies 4 + 3 and the portable 2 + 2 + 2 + 1 (an unused lane must not disturb the others).
      const std::vector<Mission> missions = sampled_missions(kind, kEnsembleGroup - 1);
      const std::vector<LaneFlight> flights = fly_in_lanes_with(isa, missions, default_gains(kind));
      REQUIRE(flights.size() == missions.size());
      for (size_t p = 0; p < missions.size(); ++p) {
        INFO("plant " << p);
        const QuadrotorRun one = run_mission(missions[p]);
        const LaneFlight& f = flights[p];
        CHECK(f.status.failed == one.status.failed);
        CHECK(f.status.steps == one.status.steps);
        CHECK(close(f.metrics.position.ise, one.metrics.position.ise));
        CHECK(close(f.metrics.position.itae, one.metrics.position.itae));
        CHECK(close(f.metrics.yaw.iae, one.metrics.yaw.iae));
        CHECK(close(f.metrics.effort_voltage, one.metrics.effort_voltage));
        CHECK(close(f.metrics.max_tilt_rad, one.metrics.max_tilt_rad));
        CHECK(f.metrics.saturated_time_s == one.metrics.saturated_time_s);
        CHECK(close(f.final_position_error_m, one.metrics.final_position_error_m));
        const CostTerms<double> t = cost_terms(one.metrics);
        CHECK(close(f.terms.position_itae, t.position_itae));
        CHECK(close(f.terms.effort, t.effort));
        CHECK(close(f.terms.max_tilt_deg, t.max_tilt_deg));
      }
    }
  }
}
