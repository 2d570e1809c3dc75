// Issue 6: quadtune-report from fixture JSON (made by the tools themselves: tests/fixtures/report)
// and quadtune-bench against separate quadtune-sim runs.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"

using namespace quadtune::testing;
namespace fs = std::filesystem;

namespace {
const std::string kReport = QUADTUNE_REPORT_BINARY;
const std::string kBench = QUADTUNE_BENCH_BINARY;
const std::string kSim = QUADTUNE_SIM_BINARY;
const fs::path kFixtures = fs::path(QUADTUNE_FIXTURES_DIR) / "report";

std::string fixture_args() {
  std::string a;
  for (const char* f : {"sim.json", "sim.csv", "tune.json", "linearize.json", "comparison.json"})
    a += " '" + (kFixtures / f).string() + "'";
  return a;
}

bool has_chromium() {
  return std::system("command -v chromium > /dev/null 2>&1") == 0;
}
}  // namespace

TEST_CASE("quadtune-report writes every figure, each a valid SVG with labelled axes",
          "[cli][report]") {
  const ScratchDir scratch("report-figures");
  const fs::path& dir = scratch.path();
  const CommandResult r = run_command(kReport, fixture_args() + " --out out", dir);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  // figure → labels its axes must carry
  const std::vector<std::pair<std::string, std::vector<std::string>>> expected = {
      {"sim-position", {"time t [s]", "x [m]", "z reference"}},
      {"sim-path", {"top view", "y [m]", "side view", "z [m]"}},
      {"sim-attitude", {"angle [rad]", "φ roll"}},
      {"sim-inputs", {"U1 [N]", "U4 [N m]"}},
      {"sim-rotors", {"ω [rad/s]", "V [V]"}},
      {"sim-estimates", {"mass estimate", "mass true"}},
      {"tune-convergence", {"evaluation", "cost J", "best so far"}},
      {"linearize-bode-roll", {"frequency ω [rad/s]", "magnitude [dB]", "phase [deg]", "PM "}},
      {"linearize-nyquist-x", {"Re L(jω)", "Im L(jω)", "unit circle"}},
      {"comparison-comparison", {"ITAE [m s²]", "backstepping"}},
  };
  for (const auto& [name, labels] : expected) {
    const fs::path svg = dir / "out" / (name + ".svg");
    INFO(name);
    REQUIRE(fs::exists(svg));
    const std::string text = read_text(svg);
    for (const std::string& l : labels) CHECK(text.find(l) != std::string::npos);
  }
  for (const char* loop : {"z", "roll", "pitch", "yaw", "x", "y"}) {
    CHECK(fs::exists(dir / "out" / ("linearize-bode-" + std::string(loop) + ".svg")));
    CHECK(fs::exists(dir / "out" / ("linearize-nyquist-" + std::string(loop) + ".svg")));
  }
  // Every SVG is well-formed XML (Python's expat parser as the independent check).
  const std::string parse =
      "python3 -c \"import glob, sys, xml.etree.ElementTree as E\n"
      "files = glob.glob(sys.argv[1] + '/*.svg')\n"
      "[E.parse(f) for f in files]\n"
      "print(len(files))\" '" +
      (dir / "out").string() + "' > count.txt";
  REQUIRE(std::system(("cd '" + dir.string() + "' && " + parse).c_str()) == 0);
  CHECK(std::stoi(read_text(dir / "count.txt")) == 20);  // 6 sim + 1 tune + 12 loop + 1 comparison
  const std::string md = read_text(dir / "out" / "report.md");
  CHECK(md.find("## Tuning: cascade-pid on aerodrome (") != std::string::npos);
  CHECK(md.find("| x.kp |") != std::string::npos);  // the gains table
  CHECK(md.find("![Optimizer convergence](tune-convergence.svg)") != std::string::npos);
  CHECK(md.find("| roll (U2) |") != std::string::npos);  // the margins table
  const std::string html = read_text(dir / "out" / "index.html");
  CHECK(html.find("<script") == std::string::npos);  // self-contained, nothing to run
  CHECK(html.find("http://www.w3.org/2000/svg") != std::string::npos);
  CHECK(html.find("src=\"http") == std::string::npos);
}

TEST_CASE("The HTML report renders in headless Chromium without console errors",
          "[cli][report][chromium]") {
  // scripts/install-deps installs Chromium and CI runs it: a missing browser is a failure, not
  // a skip that would pass without checking anything.
  REQUIRE(has_chromium());
  const ScratchDir scratch("report-chromium");
  const fs::path& dir = scratch.path();
  REQUIRE(run_command(kReport, fixture_args() + " --out out", dir).exit_code == 0);
  const std::string page = "file://" + (dir / "out" / "index.html").string();
  const std::string flags =
      "--headless --no-sandbox --disable-gpu --disable-background-networking "
      "--enable-logging=stderr --v=0 --virtual-time-budget=2000";
  const std::string cmd = "cd '" + dir.string() + "' && timeout 120 chromium " + flags +
                          " --dump-dom '" + page + "' > dom.html 2> chromium.txt";
  REQUIRE(std::system(cmd.c_str()) == 0);
  const std::string dom = read_text(dir / "dom.html"), log = read_text(dir / "chromium.txt");
  INFO(log.substr(0, 2000));
  // Console messages from the page are logged as "CONSOLE(line)"; a page error as "Uncaught".
  CHECK(log.find("CONSOLE") == std::string::npos);
  CHECK(log.find("Uncaught") == std::string::npos);
  CHECK(dom.find("<title>quadtune report</title>") != std::string::npos);
  size_t svgs = 0;
  for (size_t at = dom.find("<svg"); at != std::string::npos; at = dom.find("<svg", at + 1)) ++svgs;
  CHECK(svgs == 20);  // every figure is in the rendered DOM
  const std::string shot = "cd '" + dir.string() + "' && timeout 120 chromium " + flags +
                           " --window-size=1100,2000 --screenshot=shot.png '" + page +
                           "' > /dev/null 2>&1";
  REQUIRE(std::system(shot.c_str()) == 0);
  REQUIRE(fs::exists(dir / "shot.png"));
  CHECK(fs::file_size(dir / "shot.png") > 50000);  // a rendered page, not a blank one
}

TEST_CASE("quadtune-report refuses bad input with exit 2 and writes nothing", "[cli][report]") {
  const ScratchDir scratch("report-bad");
  const fs::path& dir = scratch.path();
  write_text(dir / "broken.json", "{\"schema\": ");
  write_text(dir / "other.json", R"({"schema": "someone.else/1"})");
  write_text(dir / "noschema.json", R"({"metrics": {}})");
  write_text(dir / "bad.csv", "t,x\n0,1\n0.1,abc\n");
  write_text(dir / "tune.json", R"({"schema": "quadtune.tune/1", "scenarios": []})");
  for (const auto& [file, message] : std::vector<std::pair<std::string, std::string>>{
           {"broken.json", "broken.json"},
           {"other.json", "other.json: /schema: unknown kind \"someone.else/1\""},
           {"noschema.json", "noschema.json: /schema: missing"},
           {"bad.csv", "bad.csv: line 3: bad value \"abc\""},
           {"tune.json", "tune.json: /law: missing"},
           {"missing.json", "missing.json"}}) {
    const CommandResult r = run_command(kReport, file + " --out out", dir);
    INFO(file << " -> " << r.err);
    CHECK(r.exit_code == 2);
    CHECK(r.err.find(message) != std::string::npos);
    CHECK_FALSE(fs::exists(dir / "out" / "index.html"));
    CHECK_FALSE(fs::exists(dir / "out" / "report.md"));
  }
}

TEST_CASE("quadtune-bench figures equal separate quadtune-sim runs", "[cli][bench]") {
  const ScratchDir scratch("bench-vs-sim");
  const fs::path& dir = scratch.path();
  const CommandResult r = run_command(
      kBench, "--controller pid --controller backstepping --scenario helix --out c.json", dir);
  REQUIRE(r.exit_code == 0);
  const auto c = nlohmann::json::parse(read_text(dir / "c.json"));
  CHECK(c["schema"] == "quadtune.comparison/2");
  REQUIRE(c["results"].size() == 2);
  for (const auto& cell : c["results"]) {
    const std::string controller = cell["controller"];
    REQUIRE(run_command(kSim, "--controller " + controller + " --scenario helix --out s.json", dir)
                .exit_code == 0);
    const auto s = nlohmann::json::parse(read_text(dir / "s.json"));
    INFO(controller);
    CHECK(cell["runs"] == 1);
    CHECK(cell["failures"] == 0);
    CHECK(cell["itae"]["mean"].get<double>() == s["metrics"]["position"]["itae"].get<double>());
    CHECK(cell["position_rms_m"]["mean"].get<double>() ==
          s["metrics"]["position"]["rms"].get<double>());
    CHECK(cell["effort_voltage"]["mean"].get<double>() ==
          s["metrics"]["effort_voltage"].get<double>());
  }
}

TEST_CASE("quadtune-bench over sampled plants: same figures on 1 and 2 threads",
          "[cli][bench][threads]") {
  const ScratchDir scratch("bench-threads");
  const fs::path& dir = scratch.path();
  const std::string args = "--controller pid --scenario helix --samples 3 --seed 2 --runs --out ";
  REQUIRE(run_command(kBench, args + "one.json --threads 1", dir).exit_code == 0);
  REQUIRE(run_command(kBench, args + "two.json --threads 2", dir).exit_code == 0);
  auto one = nlohmann::json::parse(read_text(dir / "one.json"));
  auto two = nlohmann::json::parse(read_text(dir / "two.json"));
  CHECK(one["results"] == two["results"]);
  CHECK(one["runs"] == two["runs"]);
  REQUIRE(one["runs"].size() == 4);
  double worst = 0.0;
  for (const auto& run : one["runs"]) worst = std::max(worst, run["itae"].get<double>());
  CHECK(one["results"][0]["itae"]["worst"] == worst);
  CHECK(one["plants"] == 4);
  CHECK(one["plant_samples"].size() == 4);
  CHECK(one["plant_samples"][0] == "nominal");
  // Without --runs, no record grows with the samples: the cells alone.
  REQUIRE(run_command(kBench,
                      "--controller pid --scenario helix --samples 3 --seed 2 --out lean.json", dir)
              .exit_code == 0);
  auto lean = nlohmann::json::parse(read_text(dir / "lean.json"));
  CHECK(lean["results"] == one["results"]);
  CHECK_FALSE(lean.contains("runs"));
  CHECK_FALSE(lean.contains("plant_samples"));
}
