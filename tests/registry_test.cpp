// Issue 11, item 3: the controller registry is the one table of laws. Its answers are checked
// against the SPEC: §4.1 (cascade PID, Table 3.3: 18 gains), §4.2 (backstepping: k1..k12),
// §4.3 (adaptive backstepping: c1..c12 and four adaptation gains), §4.4 (MRAC), §4.5 (rotor
// ASMC), and against the command-line names of DESIGN ("pid|backstepping|adaptive").
#include <catch2/catch.hpp>

#include "quadtune/control/registry.hpp"

using namespace quadtune;

TEST_CASE("The registry names every controller once and resolves adaptive by scenario",
          "[registry]") {
  // DESIGN's three first, then any law the list adds (a build with the test law: "or pd").
  REQUIRE(controller_kinds().size() == kQuadrotorLawCount);
  CHECK(controller_name(controller_kinds()[0]) == "pid");
  CHECK(controller_name(controller_kinds()[1]) == "backstepping");
  CHECK(controller_name(controller_kinds()[2]) == "adaptive");
  if (kQuadrotorLawCount == 3) CHECK(controller_names_help() == "pid, backstepping or adaptive");
  CHECK(controller_names_help().rfind("pid, backstepping", 0) == 0);
  for (ControllerKind k : controller_kinds()) {
    ControllerKind back{};
    REQUIRE(parse_controller_name(controller_name(k), &back));
    CHECK(back == k);
  }
  ControllerKind k{};
  CHECK_FALSE(parse_controller_name("lqr", &k));
  // "adaptive" is three laws, resolved here and nowhere else.
  CHECK(law_of(ControllerKind::kAdaptive, ScenarioKind::kQuadrotor).name ==
        "adaptive-backstepping");
  CHECK(law_of(ControllerKind::kAdaptive, ScenarioKind::kMrac).name == "mrac");
  CHECK(law_of(ControllerKind::kAdaptive, ScenarioKind::kRotor).name == "rotor-asmc");
  CHECK(law_of(ControllerKind::kPid, ScenarioKind::kQuadrotor).name == "cascade-pid");
  CHECK(default_controller(ScenarioKind::kMrac) == ControllerKind::kAdaptive);
  CHECK(default_controller(ScenarioKind::kQuadrotor) == ControllerKind::kPid);
  CHECK_FALSE(controller_flies(ControllerKind::kPid, builtin_scenario("mrac-sine").value()));
  CHECK(controller_flies(ControllerKind::kAdaptive, builtin_scenario("mrac-sine").value()));
  CHECK(controller_flies(ControllerKind::kBackstepping, builtin_scenario("helix").value()));
}

TEST_CASE("Every law in the registry has named, bounded default gains", "[registry]") {
  // The quadrotor laws of their one list, then the two single-state examples.
  REQUIRE(laws().size() == kQuadrotorLawCount + 2);
  for (const LawEntry& law : laws()) {
    INFO(law.name);
    const NamedGains g = law.default_gains();
    CHECK(g.size() > 0);
    int tunable = 0;  // a gain with equal bounds is a parameter the tuner holds (px4's limits)
    for (const GainSpec& s : g.specs()) {
      INFO(s.name);
      CHECK(s.lower <= s.upper);
      tunable += s.lower < s.upper;
      CHECK(s.value >= s.lower);
      CHECK(s.value <= s.upper);
    }
    CHECK(tunable > 0);
    for (std::string_view a : law.adaptation_gains) CHECK(g.contains(a));
    // Only quadrotor laws have a hover to linearize about.
    CHECK((law.linearization == Linearization::kNone) ==
          (law.scenarios != ScenarioKind::kQuadrotor));
  }
  CHECK(law_of(ControllerKind::kPid, ScenarioKind::kQuadrotor).default_gains().size() == 18);
  CHECK(law_of(ControllerKind::kPid, ScenarioKind::kQuadrotor).default_gains().get("U3.kd") ==
        4.0);  // Table 3.3
  CHECK(law_of(ControllerKind::kBackstepping, ScenarioKind::kQuadrotor).default_gains().size() ==
        12);
  CHECK(law_of(ControllerKind::kAdaptive, ScenarioKind::kQuadrotor).adaptation_gains.size() == 4);
  CHECK(law_of(ControllerKind::kAdaptive, ScenarioKind::kMrac).default_gains().get("gamma") ==
        2.0);  // SPEC §4.4
  // Exact Jet gradients of J: every quadrotor law (one template over the scalar); the
  // single-state examples are not tuned.
  for (ControllerKind k : controller_kinds())
    CHECK(law_of(k, ScenarioKind::kQuadrotor).jet_gradient);
  CHECK_FALSE(law_of(ControllerKind::kAdaptive, ScenarioKind::kMrac).jet_gradient);
  // The gain counts each law's scalar template takes, equal to its registry entry's.
  CHECK(CascadePid::kGains == 18);
  CHECK(Backstepping::kGains == 12);
  CHECK(AdaptiveBackstepping::kGains ==
        static_cast<int>(
            law_of(ControllerKind::kAdaptive, ScenarioKind::kQuadrotor).default_gains().size()));
}
