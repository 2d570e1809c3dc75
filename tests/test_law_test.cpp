// The test-only law (tests/laws/cascade_pd.*, built with -DQUADTUNE_TEST_LAW=ON, as the asan
// preset does): a law added with its own two files and one entry in QuadrotorLaws flies,
// tunes with Jet gradients, linearizes and is named in the tools' help. The generic law tests
// (tune_gain_test, gradient_kernel_test, ensemble_test, allocation_test, sim_test,
// report_readers_test) fly it too, from the same list.
//
// Oracle: the PD cascade is the thesis cascade PID with every integral gain 0 (SPEC §4.1: the
// same loops, limits and feed-forward), so it must fly bit for bit as the PID with ki = 0, and
// its closed loop at hover (the PID's idle integrators are left out of the PID's) must have the
// PID's eigenvalues and margins.
#include <catch2/catch.hpp>

#ifdef QUADTUNE_TEST_LAW

#include <algorithm>
#include <cmath>
#include <complex>

#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "quadtune/control/registry.hpp"
#include "quadtune/linear/loop_analysis.hpp"
#include "quadtune/sim/mission.hpp"

using namespace quadtune;
using quadtune::testing::run_command;
using quadtune::testing::ScratchDir;

namespace {

ControllerKind pd_kind() {
  ControllerKind k{};
  REQUIRE(parse_controller_name("pd", &k));
  return k;
}

// The cascade PID's Table 3.3 gains with every ki set to 0.
NamedGains pid_without_integrals() {
  NamedGains g = law_of(ControllerKind::kPid, ScenarioKind::kQuadrotor).default_gains();
  const std::vector<GainSpec> specs = g.specs();
  for (const GainSpec& s : specs)
    if (s.name.ends_with(".ki")) g.set(s.name, 0.0);
  return g;
}

}  // namespace

TEST_CASE("The test law is in the registry and the tools' help from its one list entry",
          "[registry][test-law]") {
  const ControllerKind pd = pd_kind();
  const LawEntry& law = law_of(pd, ScenarioKind::kQuadrotor);
  CHECK(law.name == "cascade-pd");
  CHECK(law.default_gains().size() == 12);
  CHECK(law.jet_gradient);
  CHECK(controller_name(pd) == "pd");
  CHECK(controller_names_help() == "pid, backstepping, adaptive, px4 or pd");
  ScratchDir dir("test-law-help");
  for (const char* tool : {QUADTUNE_SIM_BINARY, QUADTUNE_TUNE_BINARY, QUADTUNE_LINEARIZE_BINARY}) {
    const auto r = run_command(tool, "--help", dir.path());
    INFO(tool);
    CHECK(r.exit_code == 0);
    CHECK(r.out.find("adaptive, px4 or pd") != std::string::npos);
  }
}

TEST_CASE("The test law flies every thesis scenario as the PID with its integral gains at 0",
          "[sim][test-law]") {
  const NamedGains pid_gains = pid_without_integrals();
  for (const char* name : {"helix", "helix-climb", "aerodrome", "adaptive-yaw"}) {
    Mission pd;
    pd.controller.kind = pd_kind();
    pd.scenario = *builtin_scenario(name);
    Mission pid = pd;
    pid.controller.kind = ControllerKind::kPid;
    for (const GainSpec& g : pid_gains.specs()) pid.gains.emplace_back(g.name, g.value);
    const QuadrotorRun a = run_mission(pd);
    const QuadrotorRun b = run_mission(pid);
    INFO(name);
    CHECK(a.status.steps == b.status.steps);
    CHECK(a.status.failed == b.status.failed);
    CHECK(a.metrics.position.itae == b.metrics.position.itae);
    CHECK(a.metrics.final_position_error_m == b.metrics.final_position_error_m);
    CHECK(a.metrics.max_tilt_rad == b.metrics.max_tilt_rad);
  }
}

TEST_CASE("The test law's loop margins are the PID's with idle integrators", "[linear][test-law]") {
  Mission pd;
  pd.controller.kind = pd_kind();
  Mission pid = pd;
  pid.controller.kind = ControllerKind::kPid;
  const QuadrotorPlant plant = QuadrotorPlant::nominal(pd.vehicle);
  const LoopAnalysis a = analyze_mission(pd, plant, mission_gains(pd), HoverPoint{});
  const LoopAnalysis b = analyze_mission(pid, plant, pid_without_integrals(), HoverPoint{});
  // The plant's 16 states: a PD law has none, and a PID integrator with ki = 0, on which
  // nothing depends, is left out of the closed loop (closed_loop_model.cpp).
  CHECK(a.closed_loop.sys.states() == 16);
  CHECK(b.closed_loop.sys.states() == 16);
  REQUIRE(a.eigenvalues.size() == b.eigenvalues.size());
  for (size_t k = 0; k < a.eigenvalues.size(); ++k)
    CHECK(std::abs(a.eigenvalues[k] - b.eigenvalues[k]) <=
          1e-9 * std::max(1.0, std::abs(b.eigenvalues[k])));
  REQUIRE(a.loops.size() == b.loops.size());
  for (size_t k = 0; k < a.loops.size(); ++k) {
    const LoopMargins& ma = a.loops[k].margins;
    const LoopMargins& mb = b.loops[k].margins;
    INFO("loop " << k);
    REQUIRE(std::isfinite(ma.phase_margin_deg));
    CHECK(ma.phase_margin_deg == Approx(mb.phase_margin_deg).epsilon(1e-7));
    CHECK(ma.gain_crossover_rad_s == Approx(mb.gain_crossover_rad_s).epsilon(1e-7));
    CHECK(ma.disk.alpha == Approx(mb.disk.alpha).epsilon(1e-7));
  }
}

TEST_CASE("quadtune-tune tunes the test law with its Jet gradient and lowers J",
          "[tune][test-law]") {
  ScratchDir dir("test-law-tune");
  const auto r = run_command(QUADTUNE_TUNE_BINARY,
                             "--controller pd --scenario aerodrome --limits none --no-validate "
                             "--optimizer nlopt:LD_MMA --max-evals 20 --seed 1 --out tune.json",
                             dir.path());
  REQUIRE(r.exit_code == 0);
  const auto report = nlohmann::json::parse(quadtune::testing::read_text(dir.path() / "tune.json"));
  CHECK(report["law"] == "cascade-pd");
  CHECK(report["gradient"] == "jet");  // the exact gradient, not differences
  CHECK(report["best"]["cost"].get<double>() < report["initial"]["cost"].get<double>());
}

#endif  // QUADTUNE_TEST_LAW
