// libFuzzer target: any bytes as a --config file, and what it describes flown. The config goes
// through quadtune-sim's own path (tools/common/mission_args.hpp) and, when accepted, its
// mission is flown on a short horizon with a work budget — every signal type, vehicle field,
// plant perturbation, controller and its options — and reported (sim JSON, trajectory CSV).
// Acceptance or InputError are the answers; a crash, leak, hang or any other exception is a
// finding.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>

#include "common/mission_args.hpp"
#include "quadtune/io/config.hpp"
#include "quadtune/io/files.hpp"
#include "quadtune/io/input_error.hpp"
#include "quadtune/io/sim_report.hpp"

namespace {

// The horizon a fuzzed mission flies: at most this many integration steps (fixed step) or
// controller periods (the adaptive oracle), so that one input is a bounded amount of work.
constexpr double kMaxFuzzSteps = 400;
constexpr double kMaxOracleSteps = 20;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace quadtune;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const Config cfg = parse_config(parse_json_text(text, "fuzz.json"), "fuzz.json");
    Mission m = tools::sim_mission(cfg, "fuzz.json", "", {}, "");
    const double steps =
        m.simulation.integrator == Integrator::kRk4 ? kMaxFuzzSteps : kMaxOracleSteps;
    m.scenario.duration_s = std::min(
        m.scenario.duration_s, steps * m.simulation.dt_s * m.simulation.controller_period_steps);
    m.simulation.log_every_steps = 7;  // the trajectory path too
    std::string out;
    if (m.scenario.kind == ScenarioKind::kQuadrotor) {
      const QuadrotorRun run = run_mission(m);
      out = sim_report(m, run).dump() + trajectory_csv(run.trajectory);
    } else {
      const TrackingRun run = run_tracking_mission(m);
      out = sim_report(m, run).dump() + trajectory_csv(run.trajectory);
    }
    if (out.empty()) __builtin_trap();  // a report always has its schema
  } catch (const InputError&) {
    // the expected answer to bad input
  }
  return 0;
}
