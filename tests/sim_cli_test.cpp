// quadtune-sim as a user runs it: the default mission, and every kind of bad input exiting 2
// with one message that names the file and JSON path, and writing no output file.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"

using namespace quadtune::testing;
namespace fs = std::filesystem;

namespace {

const std::string kSim = QUADTUNE_SIM_BINARY;

struct BadInput {
  const char* what;
  const char* config;    // contents of config.json ("" = do not write one)
  const char* args;      // extra arguments
  const char* expected;  // substring of the one stderr message
};

// Runs the case with --out and --trajectory and checks: exit 2, the one expected message, and
// neither output file written.
void expect_rejected(const BadInput& c) {
  const ScratchDir scratch("sim-bad");
  const fs::path& dir = scratch.path();
  std::string args = std::string(c.args) + " --out out.json --trajectory out.csv";
  if (*c.config) {
    write_text(dir / "config.json", c.config);
    args = "--config config.json " + args;
  }
  const CommandResult r = run_command(kSim, args, dir);
  INFO(c.what << ": stderr = " << r.err);
  CHECK(r.exit_code == 2);
  CHECK(r.err.find(c.expected) != std::string::npos);
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);  // one message
  CHECK_FALSE(fs::exists(dir / "out.json"));
  CHECK_FALSE(fs::exists(dir / "out.csv"));
}

}  // namespace

TEST_CASE("quadtune-sim flies the embedded default and writes the sim JSON", "[cli][sim]") {
  const ScratchDir scratch("sim-default");
  const fs::path& dir = scratch.path();
  const CommandResult r = run_command(kSim, "--out sim.json --trajectory traj.csv", dir);
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(read_text(dir / "sim.json"));
  CHECK(j["schema"] == "quadtune.sim/1");
  CHECK(j["controller"] == "pid");
  CHECK(j["scenario"] == "aerodrome");
  CHECK(j["failed"] == false);
  CHECK(j["failure_time_s"].is_null());
  for (const char* key : {"ise", "iae", "itae", "rms", "max"})
    CHECK(j["metrics"]["position"][key].is_number());
  CHECK(j["metrics"]["steps"].size() == 8);
  CHECK(j["gains"]["U3.kd"] == 4.0);  // Table 3.3
  // 50 s logged every 10 steps of 1 ms: 5000 rows + the final sample + header.
  const std::string csv = read_text(dir / "traj.csv");
  CHECK(std::count(csv.begin(), csv.end(), '\n') == 5002);
  CHECK(csv.rfind("t,x,y,z,", 0) == 0);
  for (const auto& entry : fs::directory_iterator(dir))  // no temporary left (files.cpp: .qt-*)
    CHECK(entry.path().filename().string().rfind(".qt-", 0) != 0);
}

TEST_CASE("quadtune-sim takes gains from a gains file and a tune report", "[cli][sim]") {
  const ScratchDir scratch("sim-gains");
  const fs::path& dir = scratch.path();
  write_text(dir / "gains.json", R"({"U3.kp": 1.0, "U3.kd": 0.8})");
  write_text(dir / "report.json",
             R"({"schema": "quadtune.tune/1", "best": {"gains": {"U3.kp": 1.0, "U3.kd": 0.8}}})");
  for (const char* file : {"gains.json", "report.json"}) {
    const CommandResult r =
        run_command(kSim, std::string("--gains ") + file + " --out o.json", dir);
    REQUIRE(r.exit_code == 0);
    const auto j = nlohmann::json::parse(read_text(dir / "o.json"));
    CHECK(j["gains"]["U3.kd"] == 0.8);
    CHECK(j["gains"]["U2.kp"] == 1.0);
  }
}

TEST_CASE("quadtune-sim rejects bad input with exit 2 and writes nothing", "[cli][sim]") {
  const BadInput cases[] = {
      {"malformed JSON", R"({"vehicle": {"mass": }})", "", "config.json: malformed JSON"},
      {"truncated JSON", R"({"vehicle": {"mass": 0.5)", "", "config.json: malformed JSON"},
      {"unknown top-level key", R"({"vehicel": {}})", "", "config.json: /vehicel: unknown key"},
      {"unknown nested key", R"({"vehicle": {"masss": 1}})", "",
       "config.json: /vehicle/masss: unknown key"},
      {"wrong type", R"({"vehicle": {"mass": "heavy"}})", "",
       "config.json: /vehicle/mass: expected a number"},
      {"zero mass", R"({"vehicle": {"mass": 0}})", "",
       "config.json: /vehicle/mass: expected a positive"},
      {"negative inertia", R"({"vehicle": {"Ix": -1e-3}})", "",
       "config.json: /vehicle/Ix: expected a finite number >= 0"},
      {"negative motor gain", R"({"vehicle": {"motor": {"b": -280}}})", "",
       "config.json: /vehicle/motor/b"},
      {"non-finite number", R"({"vehicle": {"mass": 1e999}})", "", "config.json: malformed JSON"},
      {"NaN as a string", R"({"vehicle": {"Iz": "NaN"}})", "",
       "config.json: /vehicle/Iz: expected a number"},
      {"rotors too weak", R"({"vehicle": {"motor": {"max_voltage": 3}}})", "",
       "config.json: /vehicle/motor/max_voltage"},
      {"unknown scenario in config", R"({"scenario": "moon-landing"})", "",
       "config.json: /scenario: unknown scenario"},
      {"bad signal",
       R"({"scenario": {"reference": {"x": {"type": "piecewise", "times_s": [5], "values": [1]}}}})",
       "", "/scenario/reference/x/values"},
      {"negative gain", R"({"gains": {"x.kp": -0.07}})", "",
       "config.json: /gains/x.kp: expected a finite number >= 0"},
      {"unknown gain", R"({"gains": {"x.kq": 0.07}})", "",
       "config.json: /gains/x.kq: unknown gain"},
      {"bad time step", R"({"simulation": {"dt_s": 0}})", "", "config.json: /simulation/dt_s"},
      {"unknown scenario on the command line", "", "--scenario moon-landing",
       "unknown scenario \"moon-landing\""},
      {"missing config file", "", "--config absent.json", "absent.json: cannot open file"},
      {"unknown controller", "", "--controller lqr", "--controller: unknown controller"},
  };
  for (const BadInput& c : cases) {
    SECTION(c.what) {
      expect_rejected(c);
    }
  }
}

TEST_CASE("Every example config flies without failure", "[cli][sim][examples]") {
  const ScratchDir scratch("sim-examples");
  const fs::path& dir = scratch.path();
  int count = 0;
  for (const auto& entry : fs::directory_iterator(QUADTUNE_EXAMPLES_DIR)) {
    if (entry.path().extension() != ".json") continue;
    ++count;
    const CommandResult r =
        run_command(kSim, "--config '" + entry.path().string() + "' --out o.json", dir);
    INFO(entry.path() << ": " << r.err);
    REQUIRE(r.exit_code == 0);
    CHECK(nlohmann::json::parse(read_text(dir / "o.json"))["failed"] == false);
  }
  CHECK(count >= 2);
}

TEST_CASE("quadtune-sim flies every controller on every quadrotor scenario", "[cli][sim]") {
  const ScratchDir scratch("sim-matrix");
  const fs::path& dir = scratch.path();
  for (const char* controller : {"pid", "backstepping", "adaptive"}) {
    for (const char* scenario :
         {"helix", "helix-climb", "aerodrome", "adaptive-yaw", "adaptive-altitude"}) {
      const CommandResult r = run_command(
          kSim,
          std::string("--controller ") + controller + " --scenario " + scenario + " --out o.json",
          dir);
      INFO(controller << " on " << scenario << ": " << r.err);
      REQUIRE(r.exit_code == 0);
      const auto j = nlohmann::json::parse(read_text(dir / "o.json"));
      CHECK(j["controller"] == controller);
      CHECK(j["failed"] == false);
      CHECK(j.contains("estimates") == (std::string(controller) == "adaptive"));
    }
  }
}

TEST_CASE("quadtune-sim reports estimates in the JSON and the trajectory", "[cli][sim]") {
  const ScratchDir scratch("sim-estimates");
  const fs::path& dir = scratch.path();
  CommandResult r = run_command(
      kSim, "--controller adaptive --scenario adaptive-altitude --out a.json --trajectory a.csv",
      dir);
  REQUIRE(r.exit_code == 0);
  auto j = nlohmann::json::parse(read_text(dir / "a.json"));
  CHECK(j["law"] == "adaptive-backstepping");
  CHECK(j["estimates"]["mass"]["true"] == Approx(0.50));
  CHECK(j["estimates"]["mass"]["final"] == Approx(0.50).epsilon(0.01));
  CHECK(read_text(dir / "a.csv").find(",mass_hat") != std::string::npos);
  // The MRAC example flies its own adaptive law without naming a controller.
  r = run_command(kSim, "--scenario mrac-sine --out m.json --trajectory m.csv", dir);
  REQUIRE(r.exit_code == 0);
  j = nlohmann::json::parse(read_text(dir / "m.json"));
  CHECK(j["law"] == "mrac");
  CHECK(j["estimates"]["k_r"]["final"] == Approx(4.0 / 3.0).epsilon(0.01));
  CHECK(j["metrics"]["tracking"]["rms"].is_number());
  CHECK(read_text(dir / "m.csv").rfind("t,y,y_ref,r,u,k_r_hat,k_y_hat", 0) == 0);
}

TEST_CASE("quadtune-sim rejects controller/scenario mismatches and bad gains", "[cli][sim]") {
  const BadInput cases[] = {
      {"pid on the MRAC example", "", "--controller pid --scenario mrac-sine",
       "cannot fly scenario \"mrac-sine\""},
      {"backstepping on the rotor example", "", "--controller backstepping --scenario rotor-asmc",
       "cannot fly scenario \"rotor-asmc\""},
      {"negative backstepping gain", R"({"controller": "backstepping", "gains": {"roll.k1": -2}})",
       "", "config.json: /gains/roll.k1: expected a finite number >= 0"},
      {"PID gain given to backstepping", R"({"controller": "backstepping", "gains": {"U1.kp": 2}})",
       "", "config.json: /gains/U1.kp: unknown gain for backstepping"},
      {"non-finite adaptation gain", R"({"controller": "adaptive", "gains": {"gamma.z": 1e400}})",
       "", "config.json: malformed JSON"},
      {"adaptation gain as text", R"({"controller": "adaptive", "gains": {"gamma.psi": "fast"}})",
       "", "config.json: /gains/gamma.psi: expected a number"},
  };
  for (const BadInput& c : cases) {
    SECTION(c.what) {
      expect_rejected(c);
    }
  }
}

TEST_CASE("quadtune-sim writes neither output when one cannot be written", "[cli][sim]") {
  // The JSON and the CSV are staged together (AtomicOutputs): an unwritable trajectory path must
  // not leave a metrics file behind, nor temporaries.
  const ScratchDir scratch("sim-unwritable");
  const fs::path& dir = scratch.path();
  const CommandResult r = run_command(kSim, "--out o.json --trajectory no-such-dir/t.csv", dir);
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("no-such-dir/t.csv: its directory") != std::string::npos);
  CHECK(r.err.find("does not exist") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "o.json"));
  for (const auto& entry : fs::directory_iterator(dir))  // files.cpp names temporaries .qt-*
    CHECK(entry.path().filename().string().rfind(".qt-", 0) != 0);
}

TEST_CASE("quadtune-sim --help prints the usage and exits 0", "[cli][sim]") {
  const ScratchDir scratch("sim-help");
  const fs::path& dir = scratch.path();
  const CommandResult r = run_command(kSim, "--help", dir);
  CHECK(r.exit_code == 0);
  CHECK(r.out.find("--scenario") != std::string::npos);
  CHECK(r.out.find("aerodrome") != std::string::npos);
}

TEST_CASE("quadtune-sim takes a user scenario from its own JSON file", "[cli][sim]") {
  const ScratchDir scratch("sim-scenario-file");
  const fs::path& dir = scratch.path();
  write_text(dir / "hop.json", R"({"name": "hop", "duration_s": 10,
      "reference": {"z": {"type": "piecewise", "times_s": [1], "values": [0, 2]}}})");
  write_text(dir / "bad.json", R"({"name": "bad", "reference": {"z": {"type": "spiral"}}})");
  CommandResult r = run_command(kSim, "--scenario hop.json --out o.json", dir);
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(read_text(dir / "o.json"));
  CHECK(j["scenario"] == "hop");
  CHECK(j["simulation"]["steps"] == 10000);  // 10 s at 1 ms
  REQUIRE(j["metrics"]["steps"].size() == 1);
  CHECK(j["metrics"]["steps"][0]["to"] == 2.0);
  r = run_command(kSim, "--scenario bad.json --out o2.json", dir);
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("bad.json: /reference/z/type: unknown signal \"spiral\"") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "o2.json"));
}

TEST_CASE("quadtune-sim exits 130 on SIGINT and leaves no output", "[cli][sim]") {
  // A 20 000 s mission (about 8 s of computing) interrupted after 0.5 s (DESIGN: exit 130).
  const ScratchDir scratch("sim-sigint");
  const fs::path& dir = scratch.path();
  write_text(dir / "long.json",
             R"({"scenario": {"name": "hover", "duration_s": 20000, "reference": {"z": 1}}})");
  const std::string cmd = "cd '" + dir.string() + "' && ('" + kSim +
                          "' --config long.json --out o.json & pid=$!; sleep 0.5; kill -INT $pid;"
                          " wait $pid; echo $? > rc.txt)";
  REQUIRE(std::system(cmd.c_str()) == 0);
  CHECK(read_text(dir / "rc.txt") == "130\n");
  CHECK_FALSE(fs::exists(dir / "o.json"));
}

TEST_CASE("quadtune-sim --list-gains prints each law's named gains with defaults and bounds",
          "[cli][sim]") {
  const ScratchDir scratch("sim-list-gains");
  const fs::path& dir = scratch.path();
  CommandResult r = run_command(kSim, "--list-gains", dir);
  REQUIRE(r.exit_code == 0);
  auto j = nlohmann::json::parse(r.out);
  CHECK(j["law"] == "cascade-pid");
  CHECK(j["gains"].size() == 18);
  CHECK(j["gains"]["U3.kd"]["default"] == 4.0);  // Table 3.3
  CHECK(j["gains"]["U3.kd"]["lower"] == 0.0);
  r = run_command(kSim, "--controller adaptive --list-gains", dir);
  REQUIRE(r.exit_code == 0);
  j = nlohmann::json::parse(r.out);
  CHECK(j["gains"].size() == 16);  // c1..c12 and four adaptation gains
  CHECK(j["gains"].contains("gamma.psi"));
  r = run_command(kSim, "--scenario mrac-sine --list-gains", dir);
  REQUIRE(r.exit_code == 0);
  CHECK(nlohmann::json::parse(r.out)["gains"]["gamma"]["default"] == 2.0);  // SPEC §4.4
}
