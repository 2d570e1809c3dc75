// The benchmarks' hand-written loop (benchmarks/handwritten_baseline.cpp) against the library's
// mission: two implementations of the same default PID aerodrome flight (SPEC §4, §5, §6), one a
// single function of plain doubles, the other the templated kernel. They must agree, or the
// yardstick `quadtune-benchmarks` divides by would time other work than the missions do.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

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

TEST_CASE("The gains-as-data hand-written loop flies the gains it is given", "[sim][bench]") {
  // benchmarks' HandwrittenGainsAsData: the same loop with its 18 gains read at run time and an
  // integral on all six loops. With Table 3.3's gains it must match the mission as the yardstick
  // does; with other gains, integrals on every loop among them, the mission flown with those
  // gains (Mission::gains, the names of CascadePid::default_gains()).
  struct Case {
    const char* what;
    bench::HandwrittenGains gains;
    std::vector<std::pair<std::string, double>> named;
  };
  bench::HandwrittenGains retuned;
  retuned.x = {0.09, 0.01, 0.55};
  retuned.y = {0.12, 0.015, 0.75};
  retuned.z = {20.0, 6.0, 11.0};
  retuned.roll = {1.2, 0.05, 0.9};
  retuned.pitch = {0.6, 0.04, 3.5};
  retuned.yaw = {1.4, 0.1, 1.3};
  const std::vector<std::pair<std::string, double>> retuned_named = {
      {"x.kp", 0.09},  {"x.ki", 0.01},  {"x.kd", 0.55}, {"y.kp", 0.12},  {"y.ki", 0.015},
      {"y.kd", 0.75},  {"U1.kp", 20.0}, {"U1.ki", 6.0}, {"U1.kd", 11.0}, {"U2.kp", 1.2},
      {"U2.ki", 0.05}, {"U2.kd", 0.9},  {"U3.kp", 0.6}, {"U3.ki", 0.04}, {"U3.kd", 3.5},
      {"U4.kp", 1.4},  {"U4.ki", 0.1},  {"U4.kd", 1.3}};
  for (const Case& c : {Case{"Table 3.3", bench::HandwrittenGains{}, {}},
                        Case{"retuned, an integral on every loop", retuned, retuned_named}}) {
    INFO(c.what);
    Mission m;
    m.scenario = *builtin_scenario("aerodrome");
    m.gains = c.named;
    const QuadrotorRun run = run_mission(m);
    REQUIRE_FALSE(run.status.failed);
    const bench::HandwrittenFigures hw = bench::handwritten_aerodrome(c.gains);
    CHECK(hw.position_ise == Approx(run.metrics.position.ise).epsilon(1e-9));
    CHECK(hw.position_itae == Approx(run.metrics.position.itae).epsilon(1e-9));
    CHECK(hw.max_tilt_rad == Approx(run.metrics.max_tilt_rad).epsilon(1e-9));
  }
  // The retuned gains fly a different mission: the comparison above is not of one flight twice.
  CHECK(bench::handwritten_aerodrome(retuned).position_ise !=
        Approx(bench::handwritten_aerodrome().position_ise).epsilon(1e-3));
}
