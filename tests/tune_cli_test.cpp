// Issue 4: quadtune-tune as a user runs it — the default run, bad input, SIGINT, threads.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"

using namespace quadtune::testing;
namespace fs = std::filesystem;

namespace {
const std::string kTune = QUADTUNE_TUNE_BINARY;
const std::string kSim = QUADTUNE_SIM_BINARY;
}  // namespace

// Issue 10, "done when": the default run (training set aerodrome, helix, adaptive-yaw; default
// limits; validation on helix-climb and adaptive-altitude) exactly as a user gets it, with the
// default budget of 1000 evaluations (about 32 s here; a shortened budget of 600 passed in the
// portable build but ended 0.2 % short on adaptive-yaw in the native one, whose FMA changes the
// optimizer's path). Table 3.3 is the start. [long]: the sanitizer preset runs the same default
// pipeline on a small budget instead (the next test).
TEST_CASE("quadtune-tune by default gives gains no worse than Table 3.3 on every thesis scenario",
          "[cli][tune][long]") {
  const ScratchDir scratch("tune-default");
  const fs::path& dir = scratch.path();
  const CommandResult r = run_command(kTune, "", dir);  // report on stdout
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["schema"] == "quadtune.tune/1");
  CHECK(j["controller"] == "pid");
  CHECK(j["optimizer"] == "nlopt:AUGLAG");  // the constrained default
  REQUIRE(j["scenarios"].size() == 3);
  CHECK(j["scenarios"][0]["name"] == "aerodrome");
  CHECK(j["scenarios"][1]["name"] == "helix");
  CHECK(j["scenarios"][2]["name"] == "adaptive-yaw");
  CHECK(j["objective"]["normalised"] == true);
  CHECK(j["objective"]["scenario_aggregate"] == "worst");
  // Normalised by the start: J(start) = 1 exactly, and J = the worst relative scenario cost.
  const double j0 = j["initial"]["cost"], j1 = j["best"]["cost"];
  CHECK(j0 == 1.0);
  INFO("J " << j0 << " -> " << j1);
  CHECK(j1 < 1.0);
  double worst = 0.0;
  for (const auto& rel : j["best"]["robust"]["scenario_relative"])
    worst = std::max(worst, rel.get<double>());
  CHECK(j1 == Approx(worst).epsilon(1e-12));
  // SPEC §4.1: Table 3.3 on aerodrome has ITAE 6150 m s².
  CHECK(j["initial"]["gains"]["U3.kd"] == 4.0);
  CHECK(j["initial"]["metrics"]["aerodrome"]["metrics"]["position"]["itae"].get<double>() ==
        Approx(6150.0).epsilon(2e-3));
  // No worse than Table 3.3 on the training scenarios, peak tilt within 35°.
  for (const auto& s : j["scenarios"]) {
    const std::string name = s["name"];
    const auto &a = j["initial"]["metrics"][name], &b = j["best"]["metrics"][name];
    INFO(name);
    CHECK(b["failed"] == false);
    CHECK(b["metrics"]["position"]["itae"].get<double>() <=
          a["metrics"]["position"]["itae"].get<double>());
    CHECK(b["metrics"]["max_tilt_deg"].get<double>() <= 35.0 + 1e-6);
  }
  // ... and on the validation scenarios, never trained on.
  REQUIRE(j["validation"].size() == 2);
  CHECK(j["validation"][0]["scenario"] == "helix-climb");
  CHECK(j["validation"][1]["scenario"] == "adaptive-altitude");
  CHECK(j["regressed"] == false);
  for (const auto& v : j["validation"]) {
    INFO(v["scenario"]);
    CHECK(v["regressed"] == false);
    CHECK(v["best"]["failed"] == false);
    CHECK(v["best"]["metrics"]["position"]["itae"].get<double>() <=
          v["initial"]["metrics"]["position"]["itae"].get<double>());
  }
  // helix-climb starts level: the 35° limit holds; adaptive-altitude starts at 60° roll
  // (SPEC §5), so its peak is the start's and the tuned gains add no tilt beyond it.
  CHECK(j["validation"][0]["best"]["metrics"]["max_tilt_deg"].get<double>() <= 35.0);
  CHECK(j["validation"][1]["best"]["metrics"]["max_tilt_deg"].get<double>() <=
        j["validation"][1]["initial"]["metrics"]["max_tilt_deg"].get<double>() + 1e-9);
  // Every default limit met: tilt, and PM >= 30°, |GM| >= 6 dB on all six loops at hover.
  REQUIRE(j["constraints"].size() == 13);
  for (const auto& c : j["constraints"]) {
    INFO(c["name"] << " = " << c["value"]);
    CHECK(c["met"] == true);
  }
  CHECK(j["best"]["margins"]["stable"] == true);
  for (const auto& loop : j["best"]["margins"]["loops"]) {
    INFO(loop["name"]);
    CHECK(loop["phase_margin_deg"].get<double>() >= 30.0 - 1e-6);
    if (!loop["gain_margin_db"].is_null())
      CHECK(std::abs(loop["gain_margin_db"].get<double>()) >= 6.0 - 1e-6);
  }
  CHECK(j["evaluations"] == j["history"].size());
  // The tune report is a --gains for quadtune-sim, which flies aerodrome as the report says.
  write_text(dir / "t.json", r.out);
  const CommandResult s = run_command(kSim, "--gains t.json --out a.json", dir);
  REQUIRE(s.exit_code == 0);
  const auto a = nlohmann::json::parse(read_text(dir / "a.json"));
  CHECK(a["metrics"]["position"]["itae"].get<double>() ==
        Approx(j["best"]["metrics"]["aerodrome"]["metrics"]["position"]["itae"].get<double>())
            .epsilon(1e-12));
}

// The default pipeline (three training scenarios, AUGLAG with the 13 default limits, validation
// on two more, the margins of the best gains) on a budget of 12 evaluations: what the long
// default run above covers, in a few seconds under the sanitizers. Table 3.3 itself misses some
// margin limits, so the run may end infeasible; its report must still be whole and true.
TEST_CASE("quadtune-tune's default pipeline on a small budget gives a whole, true report",
          "[cli][tune]") {
  const ScratchDir scratch("tune-default-short");
  const fs::path& dir = scratch.path();
  const CommandResult r = run_command(kTune, "--max-evals 12 --out t.json", dir);
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(read_text(dir / "t.json"));
  CHECK(j["optimizer"] == "nlopt:AUGLAG");
  REQUIRE(j["scenarios"].size() == 3);
  CHECK(j["initial"]["cost"] == 1.0);  // normalised by the start
  CHECK(j["best"]["cost"].get<double>() <= 1.0 + 1e-12);
  // SPEC §4.1: Table 3.3 on aerodrome has ITAE 6150 m s².
  CHECK(j["initial"]["metrics"]["aerodrome"]["metrics"]["position"]["itae"].get<double>() ==
        Approx(6150.0).epsilon(2e-3));
  CHECK(j["evaluations"].get<int>() <= 12);
  CHECK(j["evaluations"] == j["history"].size());
  CHECK(j["termination"]["reason"] == "max-evaluations");
  REQUIRE(j["validation"].size() == 2);
  CHECK(j["validation"][0]["scenario"] == "helix-climb");
  CHECK(j["validation"][1]["scenario"] == "adaptive-altitude");
  CHECK(j["constraints"].size() == 13);
  CHECK(j["best"]["margins"]["loops"].size() == 6);
  // The reported best gains fly aerodrome in quadtune-sim as the report says.
  const CommandResult s = run_command(kSim, "--gains t.json --out a.json", dir);
  REQUIRE(s.exit_code == 0);
  const auto a = nlohmann::json::parse(read_text(dir / "a.json"));
  CHECK(a["metrics"]["position"]["itae"].get<double>() ==
        Approx(j["best"]["metrics"]["aerodrome"]["metrics"]["position"]["itae"].get<double>())
            .epsilon(1e-12));
}

// The single-scenario problem (aerodrome alone, default weights, 18 PID gains, no limits,
// seed 1) with the unconstrained default, CMA-ES: J <= 1.25 within 400 evaluations (seeds 1–5
// end at 1.1188–1.2060, docs/tuning.md; BOBYQA, the default before it, at 1.1375–1.2053).
TEST_CASE("Single-scenario tuning reaches J <= 1.25 in 400 evaluations", "[cli][tune][long]") {
  const ScratchDir scratch("tune-single");
  const fs::path& dir = scratch.path();
  const CommandResult r = run_command(
      kTune, "--scenario aerodrome --limits none --no-validate --seed 1 --max-evals 400", dir);
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["optimizer"] == "cmaes");
  CHECK(j["objective"]["normalised"] == false);
  CHECK(j["constraints"].empty());
  CHECK(j["validation"].empty());
  const double j0 = j["initial"]["cost"], j1 = j["best"]["cost"];
  INFO("J " << j0 << " -> " << j1);
  CHECK(j0 == Approx(4.96).epsilon(1e-3));  // README: ITAE 6150 m s² / 1250 s² + yaw, effort
  CHECK(j1 <= 1.25);
  double best = j0;
  for (const auto& h : j["history"]) {
    CHECK(h[2].get<double>() <= best);  // unconstrained: the best so far never rises
    best = h[2];
  }
  CHECK(best == j1);
  CHECK(j["termination"]["reason"] == "max-evaluations");  // it used its budget
}

TEST_CASE("quadtune-tune writes the best gains as a config fragment other tools accept",
          "[cli][tune]") {
  const ScratchDir scratch("tune-fragment");
  const fs::path& dir = scratch.path();
  const CommandResult r = run_command(
      kTune,
      "--scenario aerodrome --limits none --free x.kp,x.kd --free y.kp --max-evals 30 --out "
      "t.json --gains-out g.json",
      dir);
  REQUIRE(r.exit_code == 0);
  const auto t = nlohmann::json::parse(read_text(dir / "t.json"));
  const auto g = nlohmann::json::parse(read_text(dir / "g.json"));
  CHECK(t["free"] == nlohmann::json({"x.kp", "x.kd", "y.kp"}));
  CHECK(g["gains"] == t["best"]["gains"]);
  CHECK(g["gains"]["U1.kp"] == 18.0);  // not free: stays at Table 3.3
  CHECK(t["evaluations"].get<int>() <= 30);
  CHECK(run_command(kSim, "--config g.json --out s1.json", dir).exit_code == 0);
  CHECK(run_command(kSim, "--gains g.json --out s2.json", dir).exit_code == 0);
  CHECK(read_text(dir / "s1.json") == read_text(dir / "s2.json"));
}

TEST_CASE("quadtune-tune gives the same result on 1 and 2 threads", "[cli][tune][threads]") {
  const ScratchDir scratch("tune-threads");
  const fs::path& dir = scratch.path();
  const std::string args =
      "--scenario helix --free x.kp,x.kd,U3.kp --samples 3 --seed 5 --max-evals 20 --out ";
  REQUIRE(run_command(kTune, args + "one.json --threads 1", dir).exit_code == 0);
  REQUIRE(run_command(kTune, args + "two.json --threads 2", dir).exit_code == 0);
  auto one = nlohmann::json::parse(read_text(dir / "one.json"));
  auto two = nlohmann::json::parse(read_text(dir / "two.json"));
  CHECK(one["threads"] == 1);
  CHECK(two["threads"] == 2);
  CHECK(one["best"]["gains"] == two["best"]["gains"]);
  CHECK(one["history"] == two["history"]);
  CHECK(one["best"]["robust"] == two["best"]["robust"]);
  // Robust mode reports the worst case over its 1 + 3 plants.
  const auto& cases = one["best"]["robust"]["cases"];
  REQUIRE(cases.size() == 4);
  double worst = 0.0;
  for (const auto& c : cases) worst = std::max(worst, c["cost"].get<double>());
  CHECK(one["best"]["robust"]["scenario_worst"][0] == worst);
  CHECK(one["objective"]["plants"].size() == 4);
}

TEST_CASE("quadtune-tune honours a constraint and reports it", "[cli][tune]") {
  const ScratchDir scratch("tune-constraint");
  const fs::path& dir = scratch.path();
  const CommandResult r =
      run_command(kTune,
                  "--scenario aerodrome --limits none --optimizer nlopt:LN_COBYLA "
                  "--free x.kp,x.kd,y.kp,y.kd --max-evals 150 "
                  "--constraint 'max_tilt_deg<=15' --out t.json",
                  dir);
  REQUIRE(r.exit_code == 0);
  const auto t = nlohmann::json::parse(read_text(dir / "t.json"));
  REQUIRE(t["constraints"].size() == 1);
  const auto& c = t["constraints"][0];
  CHECK(c["name"] == "max_tilt_deg");
  CHECK(c["sense"] == "<=");
  CHECK(c["met"] == true);
  // Table 3.3 peaks at 12.1° on aerodrome and the unconstrained optimum leans harder, so the
  // bound is active at the end: met, and close.
  CHECK(c["value"].get<double>() <= 15.0 + 1e-6);
  CHECK(c["value"].get<double>() >= 14.0);
  // ... and the value is the peak tilt quadtune-sim measures for those gains.
  CHECK(c["value"].get<double>() ==
        Approx(t["best"]["metrics"]["aerodrome"]["metrics"]["max_tilt_deg"].get<double>())
            .epsilon(1e-9));
  CHECK(t["best"]["cost"].get<double>() < t["initial"]["cost"].get<double>());
}

TEST_CASE("quadtune-tune refuses bad input with exit 2 and writes nothing", "[cli][tune]") {
  const ScratchDir scratch("tune-bad");
  const fs::path& dir = scratch.path();
  write_text(dir / "unknown.json", R"({"tuning": {"optimiser": "ceres"}})");
  write_text(dir / "bounds.json", R"({"tuning": {"bounds": {"x.kp": [1, 0]}}})");
  write_text(dir / "outside.json", R"({"tuning": {"bounds": {"x.kp": [0.5, 1]}}})");
  write_text(dir / "free.json", R"({"tuning": {"free": "x.kp"}})");
  write_text(dir / "mass.json", R"({"tuning": {"robust": {"mass": 1.2}}})");
  write_text(dir / "broken.json", R"({"tuning": {)");
  write_text(dir / "badvalidate.json", R"({"tuning": {"validate": ["helix", "nowhere"]}})");
  write_text(dir / "validatetype.json", R"({"tuning": {"validate": "helix"}})");
  write_text(dir / "limits.json", R"({"tuning": {"limits": "strict"}})");
  write_text(dir / "normalize.json", R"({"tuning": {"normalize": 1}})");
  struct Case {
    std::string args, message;
  };
  const Case cases[] = {
      {"--optimizer nlopt:LN_NOPE", "unknown NLopt algorithm \"LN_NOPE\""},
      {"--optimizer scipy", "unknown optimizer \"scipy\""},
      {"--free x.kp,x.nope", "no gain named \"x.nope\""},
      {"--constraint 'tilt<=3'", "unknown quantity \"tilt\""},
      {"--constraint 'max_tilt_deg<=abc'", "is not a finite number"},
      {"--optimizer nlopt:LN_BOBYQA --constraint 'max_tilt_deg<=30'", "takes no constraints"},
      {"--optimizer nlopt:GN_CRS2_LM", "takes no constraints"},  // the default limits
      {"--validate mrac-sine", "single-state example"},
      {"--validate nowhere", "unknown scenario \"nowhere\""},
      {"--validate missing.json", "missing.json"},
      {"--config badvalidate.json", "badvalidate.json: /tuning/validate/1"},
      {"--config validatetype.json", "validatetype.json: /tuning/validate: expected an array"},
      {"--limits some", "expected default or none"},
      {"--config limits.json", "limits.json: /tuning/limits: expected"},
      {"--config normalize.json", "normalize.json: /tuning/normalize: expected"},
      {"--optimizer ceres --constraint 'max_tilt_deg<=30'", "ceres handles bounds only"},
      {"--scenario mrac-sine", "single-state example"},
      {"--aggregate median", "expected mean or worst"},
      {"--weak-motor 1.5", "expected a fraction in [0, 1)"},
      {"--controller lqr", "unknown controller \"lqr\""},
      {"--config unknown.json", "unknown.json: /tuning/optimiser: unknown key"},
      {"--config bounds.json", "bounds.json: /tuning/bounds/x.kp: lower bound above upper"},
      {"--config outside.json", "lies outside its bounds"},
      {"--config free.json", "free.json: /tuning/free: expected an array of strings"},
      {"--config mass.json", "mass.json: /tuning/robust/mass: expected a fraction in [0, 1)"},
      {"--config broken.json", "broken.json"},
      {"--samples -2", "--samples"},
      {"--constraint 'roll.phase_margn_deg>=40'", "unknown quantity \"roll.phase_margn_deg\""},
      {"--controller pid --constraint 'roll.phase_margin_deg>=abc'", "not a finite number"},
  };
  for (const Case& c : cases) {
    const CommandResult r = run_command(kTune, c.args + " --out o.json --gains-out g.json", dir);
    INFO(c.args << " -> " << r.err);
    CHECK(r.exit_code == 2);
    CHECK(r.err.find(c.message) != std::string::npos);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);  // one message
    CHECK_FALSE(fs::exists(dir / "o.json"));
    CHECK_FALSE(fs::exists(dir / "g.json"));
  }
}

TEST_CASE("quadtune-tune on SIGINT writes the best so far and exits 130", "[cli][tune]") {
  const ScratchDir scratch("tune-sigint");
  const fs::path& dir = scratch.path();
  const std::string cmd = "cd '" + dir.string() + "' && ('" + kTune +
                          "' --max-evals 100000 --limits none --optimizer nlopt:GN_CRS2_LM"
                          " --out t.json"
                          " --gains-out g.json 2>err.txt & pid=$!; sleep 2; kill -INT $pid;"
                          " wait $pid; echo $? > rc.txt)";
  REQUIRE(std::system(cmd.c_str()) == 0);
  CHECK(read_text(dir / "rc.txt") == "130\n");
  REQUIRE(fs::exists(dir / "t.json"));
  REQUIRE(fs::exists(dir / "g.json"));
  const auto t = nlohmann::json::parse(read_text(dir / "t.json"));
  CHECK(t["termination"]["reason"] == "interrupted");
  CHECK(t["evaluations"].get<int>() > 1);
  CHECK(t["evaluations"].get<int>() < 100000);
  CHECK(t["best"]["cost"].get<double>() <= t["initial"]["cost"].get<double>());
  CHECK(nlohmann::json::parse(read_text(dir / "g.json"))["gains"] == t["best"]["gains"]);
}

TEST_CASE("A phase-margin constraint active at the optimum ends met", "[cli][tune][margins]") {
  // Table 3.3's x loop has PM −1.1° (the growing oscillation). Where an unconstrained tuning
  // leaves it depends on the optimizer's path (COBYLA, 400 evaluations: 21.5° in this build,
  // 42.0° in one whose sines differed in the last bits, where PM >= 35° no longer bound), so the
  // bound sits above both: PM >= 50° binds, and the tuning ends on it (50.000° here, 50.006°
  // there).
  const ScratchDir scratch("tune-pm");
  const fs::path& dir = scratch.path();
  const CommandResult r = run_command(kTune,
                                      "--scenario aerodrome --limits none --optimizer "
                                      "nlopt:LN_COBYLA "
                                      "--constraint 'x.phase_margin_deg>=50' --max-evals 400 "
                                      "--out t.json",
                                      dir);
  REQUIRE(r.exit_code == 0);
  const auto t = nlohmann::json::parse(read_text(dir / "t.json"));
  const auto& c = t["constraints"][0];
  CHECK(c["name"] == "x.phase_margin_deg");
  CHECK(c["met"] == true);
  CHECK(c["value"].get<double>() >= 50.0 - 1e-6);
  CHECK(c["value"].get<double>() <= 52.0);  // active (within 2° of the bound)
  CHECK(t["initial"]["margins"]["loops"][4]["phase_margin_deg"].get<double>() < 0.0);
  CHECK(t["best"]["margins"]["loops"][4]["name"] == "x");
  CHECK(t["best"]["margins"]["loops"][4]["phase_margin_deg"].get<double>() ==
        Approx(c["value"].get<double>()).epsilon(1e-9));
}

TEST_CASE("Tuning with PM >= 40° and GM >= 6 dB on every loop ends stable with all met",
          "[cli][tune][margins][long]") {
  const ScratchDir scratch("tune-all-margins");
  const fs::path& dir = scratch.path();
  std::string constraints;
  for (const char* loop : {"z", "roll", "pitch", "yaw", "x", "y"})
    constraints += std::string(" --constraint ") + loop + ".phase_margin_deg'>='40 --constraint " +
                   loop + ".gain_margin_db'>='6";
  const CommandResult r = run_command(kTune,
                                      "--scenario aerodrome --limits none --optimizer "
                                      "nlopt:LN_COBYLA --max-evals 600 --out t.json" +
                                          constraints,
                                      dir);
  REQUIRE(r.exit_code == 0);
  const auto t = nlohmann::json::parse(read_text(dir / "t.json"));
  REQUIRE(t["constraints"].size() == 12);
  for (const auto& c : t["constraints"]) {
    INFO(c["name"] << " = " << c["value"]);
    CHECK(c["met"] == true);
  }
  CHECK(t["best"]["margins"]["stable"] == true);
  CHECK(t["best"]["margins"]["max_real_eigenvalue"].get<double>() < 0.0);
  // quadtune-linearize, on its own path, finds the same margins for the tuned gains.
  REQUIRE(run_command(QUADTUNE_LINEARIZE_BINARY, "--gains t.json --out l.json", dir).exit_code ==
          0);
  const auto l = nlohmann::json::parse(read_text(dir / "l.json"));
  CHECK(l["closed_loop"]["stable"] == true);
  for (int k = 0; k < 6; ++k) {
    CHECK(l["loops"][k]["phase_margin_deg"].get<double>() >= 40.0 - 1e-6);
    CHECK(l["loops"][k]["phase_margin_deg"].get<double>() ==
          Approx(t["best"]["margins"]["loops"][k]["phase_margin_deg"].get<double>()).epsilon(1e-9));
  }
  CHECK(t["best"]["cost"].get<double>() < t["initial"]["cost"].get<double>());
}
