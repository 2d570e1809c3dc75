// The benchmarks' hand-written loop (benchmarks/handwritten_baseline.cpp) against the library's
// mission: two implementations of the same default PID aerodrome flight (SPEC §4, §5, §6), one a
// single function of plain doubles, the other the templated kernel. They must agree, or the
// yardstick `quadtune-benchmarks` divides by would time other work than the missions do.
#include <catch2/catch.hpp>
#include <cmath>

#include "handwritten_baseline.hpp"
#include "quadtune/sim/mission.hpp"

using namespace quadtune;

TEST_CASE("The hand-written yardstick flies the default PID aerodrome mission", "[sim][bench]") {
  Mission m;  // the defaults: thesis vehicle, Table 3.3 PID, prioritized mixer, 1 ms RK4
  m.scenario = *builtin_scenario("aerodrome");
  const QuadrotorRun run = run_mission(m);
  REQUIRE_FALSE(run.status.failed);
  const bench::HandwrittenFigures hw = bench::handwritten_aerodrome();
  // Same operations up to the order of a few sums and reciprocals of constants: the figures
  // agreed to 1.4e-16 and 1e-15 relative when this test was written. The loop as it was before
  // (a per-rotor clamp mixer, no output clamps, no altitude anti-windup, each sample against the
  // previous step's reference) gave ISE + ITAE 7331.8 against the mission's 7572.5 (3.2 %);
  // the loop without its altitude anti-windup alone moves ITAE by 8e-4, a per-rotor clamp mixer
  // alone by 9 %.
  CHECK(hw.position_ise == Approx(run.metrics.position.ise).epsilon(1e-9));
  CHECK(hw.position_itae == Approx(run.metrics.position.itae).epsilon(1e-9));
  CHECK(hw.max_tilt_rad == Approx(run.metrics.max_tilt_rad).epsilon(1e-9));
}
