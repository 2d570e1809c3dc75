// Issue 12: a corpus of hostile inputs, each with the exit code and a fragment of the one-line
// message it must give, run against the tools. None may crash, hang or write an output file.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "cli_support.hpp"

using namespace quadtune::testing;
namespace fs = std::filesystem;

namespace {

struct BadInput {
  std::string tool, args, message;
};

std::string deep_arrays(int levels) {
  return std::string(static_cast<size_t>(levels), '[') +
         std::string(static_cast<size_t>(levels), ']');
}

}  // namespace

TEST_CASE("Hostile inputs exit 2 with one message that names the place, and write nothing",
          "[cli][bad-input]") {
  const fs::path dir = scratch_dir("bad-input-corpus");
  // A config nested 100 000 deep once overflowed the stack while the error was printed.
  write_text(dir / "deep.json", "{\"vehicle\": " + deep_arrays(100000) + "}");
  write_text(dir / "deep-report.json", deep_arrays(70));
  write_text(dir / "dup.json", R"({"vehicle": {"mass": -1, "mass": 0.5}})");
  write_text(dir / "dup-nested.json", R"({"tuning": {"weights": {"effort": 1, "effort": 2}}})");
  write_text(dir / "dt-tiny.json", R"({"simulation": {"dt_s": 1e-9}})");
  write_text(dir / "dt-denormal.json", R"({"simulation": {"dt_s": 1e-300}})");
  write_text(
      dir / "long-run.json",
      R"({"simulation": {"dt_s": 1e-5}, "scenario": {"base": "aerodrome", "duration_s": 1000}})");
  write_text(dir / "evals.json", R"({"tuning": {"max_evals": 100000000}})");
  write_text(dir / "empty-d.json",
             R"({"schema": "quadtune.linearize/1", "law": "cascade-pid", "closed_loop":
                {"stable": true, "eigenvalues": [[-1, 0]], "damping_ratios": [1]},
                "loops": [{"name": "x", "break_at": "ux", "gain_margin_db": 6,
                "phase_crossover_rad_s": 1, "phase_margin_deg": 40, "gain_crossover_rad_s": 1,
                "delay_margin_s": 1, "disk_margin_alpha": 0.5, "loop_transfer":
                {"A": [[-1]], "B": [[1]], "C": [[1]], "D": []}}]})");
  fs::create_directories(dir / "a-directory");
  const std::string sim = QUADTUNE_SIM_BINARY, tune = QUADTUNE_TUNE_BINARY,
                    bench = QUADTUNE_BENCH_BINARY, report = QUADTUNE_REPORT_BINARY,
                    lin = QUADTUNE_LINEARIZE_BINARY;
  const std::vector<BadInput> cases = {
      {sim, "--config deep.json", "deep.json: /vehicle/0/0/0"},
      {sim, "--config deep.json", "nested deeper than 64 levels"},
      {tune, "--config deep.json", "nested deeper than 64 levels"},
      {report, "deep-report.json", "nested deeper than 64 levels"},
      {sim, "--config dup.json", "dup.json: /vehicle/mass: duplicate key"},
      {tune, "--config dup-nested.json", "dup-nested.json: /tuning/weights/effort: duplicate key"},
      {sim, "--config dt-tiny.json",
       "dt-tiny.json: /simulation/dt_s: expected a step in [1e-5, 0.1]"},
      {sim, "--config dt-denormal.json", "/simulation/dt_s: expected a step in"},
      {sim, "--config long-run.json", "integration steps per run; the limit is 2e+07"},
      {tune, "--config evals.json", "evals.json: /tuning/max_evals: expected at most"},
      {sim, "--config a-directory", "a-directory: is a directory"},
      {report, "a-directory", "a-directory: is a directory"},
      {report, "empty-d.json", "empty-d.json: /loops/0/loop_transfer: inconsistent sizes"},
      {bench, "--samples 2000000", "--samples: expected an integer in [0, 100000]"},
      {tune, "--samples 2000000", "--samples: expected an integer in [0, 100000]"},
      {tune, "--seed -5", "--seed: expected an integer in [0, 9223372036854775807], got -5"},
      {bench, "--seed -5", "--seed: expected an integer in [0, 9223372036854775807]"},
      {tune, "--threads 0", "--threads: expected an integer in [1, 1024]"},
      {tune, "--max-evals 1e3", "--max-evals: expected an integer in [1, 10000000], got \"1e3\""},
      {tune, "--max-time -1", "--max-time: expected a number in [0, 1e+07]"},
      {sim, "--log-every 0", "--log-every: expected an integer in [1, 100000000]"},
  };
  for (const BadInput& c : cases) {
    const CommandResult r = run_command(c.tool, c.args + " --out o.json", dir);
    INFO(fs::path(c.tool).filename().string() << " " << c.args << " -> " << r.err);
    CHECK(r.exit_code == 2);
    CHECK(r.err.find(c.message) != std::string::npos);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);  // one message
    CHECK(r.err.size() < 400);                                 // a short one
    CHECK_FALSE(fs::exists(dir / "o.json"));
    CHECK_FALSE(fs::exists(dir / "r"));
  }
  (void)lin;
}
