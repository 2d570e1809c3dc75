// quadtune-sim: one closed-loop simulation → metrics JSON (and optionally a trajectory CSV).
// With no arguments: the thesis vehicle, the thesis PID gains, the `aerodrome` scenario.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "common/mission_args.hpp"
#include "common/tool_main.hpp"
#include "quadtune/io/config.hpp"
#include "quadtune/io/files.hpp"
#include "quadtune/io/sim_report.hpp"

using namespace quadtune;

int main(int argc, char** argv) {
  CLI::App app{
      "quadtune-sim: fly one scenario with one controller and report its metrics as JSON.\n"
      "With no arguments it flies the thesis vehicle with the thesis PID gains on `aerodrome`.",
      "quadtune-sim"};
  std::string config_path, controller, gains_path, out_path, trajectory_path;
  std::vector<std::string> scenarios;
  int threads = 1, log_every = 0;
  unsigned long seed = 0;
  app.add_option("--config", config_path, "configuration JSON (vehicle, controller, gains, ...)");
  std::string vehicle_arg;
  app.add_option("--vehicle", vehicle_arg,
                 "vehicle: thesis (default), x500, crazyflie, or a vehicle JSON file");
  app.add_option("--controller", controller,
                 "the controller that flies: " + controller_names_help());
  app.add_option("--scenario", scenarios,
                 "built-in scenario name or a scenario JSON file (one for quadtune-sim)");
  app.add_option("--gains", gains_path,
                 "gains JSON: a gains object or a tune report; or a PX4 FILE.params (px4)");
  std::string export_path;
  app.add_option("--export-params", export_path,
                 "write the px4 law's gains as a QGroundControl FILE.params");
  app.add_option("--out", out_path, "write the metrics JSON here (default: stdout)");
  app.add_option("--trajectory", trajectory_path, "write the time history as CSV here");
  app.add_option("--log-every", log_every, "trajectory decimation in steps (default 10)")
      ->check(tools::integer_in(1, 100000000));
  app.add_option("--threads", threads, "accepted for symmetry with the other tools")
      ->check(tools::integer_in(1, tools::kMaxThreads));
  app.add_option("--seed", seed, "accepted for symmetry with the other tools")
      ->check(tools::integer_in(0, tools::kMaxSeed));
  bool list_gains = false;
  app.add_flag("--list-gains", list_gains,
               "print the controller's named gains (value, tuner bounds, unit) as JSON and exit");
  app.footer(
      "Built-in scenarios: helix, helix-climb, aerodrome, adaptive-yaw, adaptive-altitude,\n"
      "mrac-constant, mrac-sine, rotor-asmc. Exit codes: 0 ok, 1 internal error,\n"
      "2 bad input (nothing written).");

  return tools::run_tool(app, argc, argv, [&]() -> int {
    Config cfg = config_path.empty() ? default_config()
                                     : parse_config(read_json_file(config_path), config_path);
    if (!vehicle_arg.empty()) apply_vehicle_argument(cfg.mission, vehicle_arg);
    Mission m = tools::sim_mission(cfg, config_path, controller, scenarios, gains_path);
    if (list_gains) {
      std::cout << gain_listing(m.controller.kind, m.scenario.kind, m.vehicle).dump(2) << "\n";
      return tools::kExitOk;
    }
    if (!trajectory_path.empty())
      m.simulation.log_every_steps = log_every > 0 ? log_every
                                     : m.simulation.log_every_steps > 0
                                         ? m.simulation.log_every_steps
                                         : 10;
    const double rows =
        trajectory_rows(m.scenario.duration_s, m.simulation.dt_s, m.simulation.log_every_steps);
    if (rows > kMaxTrajectoryRows) {
      char why[200];
      std::snprintf(why, sizeof why,
                    "--trajectory: logging every %d step(s) gives %.3g rows, more than the 1e6 a "
                    "trajectory may have; use --log-every %.0f or more",
                    m.simulation.log_every_steps, rows,
                    std::ceil(m.scenario.duration_s / m.simulation.dt_s / kMaxTrajectoryRows));
      throw InputError(why);
    }
    // The JSON and the CSV appear together or not at all; the CSV is written as it is flown.
    AtomicOutputs outputs;
    std::optional<CsvTrajectoryWriter> csv;
    if (!trajectory_path.empty()) {
      csv.emplace(outputs.stream(trajectory_path));
      m.simulation.trajectory_sink = &*csv;
    }
    if (!out_path.empty()) outputs.check(out_path);  // before flying: a clash or no directory
    if (!export_path.empty())
      outputs.add(export_path, tools::export_params(export_path, m, mission_gains(m),
                                                    "quadtune-sim: the gains flown"));
    std::string report;
    char line[256];
    // The report and a one-line summary of either kind of run.
    auto render = [&](const auto& run, const char* what, const char* unit, double final_error,
                      double rms) {
      report = sim_report(m, run).dump(2) + "\n";
      std::snprintf(line, sizeof line, "%s, final %s error %.3g%s, %s RMS %.3g%s",
                    run.status.failed ? "FAILED" : "ok", what, final_error, unit, what, rms, unit);
    };
    if (m.scenario.kind == ScenarioKind::kQuadrotor) {
      const QuadrotorRun run = run_mission(m);
      render(run, "position", " m", run.metrics.final_position_error_m, run.metrics.position.rms());
    } else {
      const TrackingRun run = run_tracking_mission(m);
      render(run, "tracking", "", run.metrics.final_error, run.metrics.error.rms());
    }
    if (!out_path.empty()) outputs.add(out_path, report);
    outputs.commit();
    if (out_path.empty()) {
      std::cout << report;
    } else {
      std::fprintf(stderr, "%s %s: %s -> %s\n",
                   std::string(law_name(m.controller.kind, m.scenario.kind)).c_str(),
                   m.scenario.name.c_str(), line, out_path.c_str());
    }
    return tools::kExitOk;
  });
}
