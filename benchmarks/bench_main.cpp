// quadtune-bench: batch comparison of controllers × scenarios × sampled plants → comparison JSON.
// With no arguments: the thesis PID, backstepping and adaptive backstepping with their default
// gains on the five quadrotor scenarios, nominal plant.
#include <omp.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "common/mission_args.hpp"
#include "common/mpi_batch.hpp"
#include "common/progress_line.hpp"
#include "common/robust_args.hpp"
#include "common/threads.hpp"
#include "common/tool_main.hpp"
#include "quadtune/io/comparison_report.hpp"

using namespace quadtune;

namespace {

std::atomic<bool> g_interrupted{false};

}  // namespace

int main(int argc, char** argv) {
  // Under mpirun every rank parses the same command line; rank 0 alone speaks and writes.
  tools::Ranks ranks(&argc, &argv);
  CLI::App app{
      "quadtune-bench: compare controllers over scenarios and sampled plants (OpenMP).\n"
      "With no arguments: PID, backstepping and adaptive backstepping with their default gains\n"
      "on helix, helix-climb, aerodrome, adaptive-yaw and adaptive-altitude.",
      "quadtune-bench"};
  std::string config_path, out_path;
  std::vector<std::string> controllers, tuned, scenarios;
  int threads = omp_get_max_threads(), samples = 0;
  unsigned long seed = 0;
  tools::RobustSpreadArgs spreads;
  bool progress = false, keep_runs = false;
  app.add_option("--config", config_path, "configuration JSON (vehicle, controller options, ...)");
  std::string vehicle_arg;
  app.add_option("--vehicle", vehicle_arg,
                 "vehicle: thesis (default), x500, crazyflie, or a vehicle JSON file");
  app.add_option("--controller", controllers,
                 controller_names_help() + ", with default gains (repeatable)");
  app.add_option("--tuned", tuned,
                 "a tune report or gains fragment: its controller with those gains (repeatable)");
  app.add_option("--scenario", scenarios, "scenario name or JSON file (repeatable)");
  app.add_option("--samples", samples, "sampled plants besides the nominal one (at most 100000)")
      ->check(tools::integer_in(0, 100000));
  app.add_option("--seed", seed, "seed of the plant samples")
      ->check(tools::integer_in(0, tools::kMaxSeed));
  spreads.add_to(app);
  app.add_option("--threads", threads, "OpenMP threads (default: all)")
      ->check(tools::integer_in(1, tools::kMaxThreads));
  app.add_option("--out", out_path, "write the comparison JSON here (default: stdout)");
  app.add_flag("--runs", keep_runs,
               "list every flight and plant sample in the report (memory and output grow with "
               "--samples; without it, per-cell statistics only)");
  app.add_flag("--progress", progress, "show the progress line even when stderr is no terminal");
  app.footer("Exit codes: 0 ok, 1 internal error, 2 bad input (nothing written), 130 interrupted.");

  return tools::run_tool(app, argc, argv, [&]() -> int {
    Config cfg = config_path.empty() ? default_config()
                                     : parse_config(read_json_file(config_path), config_path);
    if (!vehicle_arg.empty()) apply_vehicle_argument(cfg.mission, vehicle_arg);
    ComparisonOptions o;
    o.base = cfg.mission;
    if (scenarios.empty() && config_path.empty())
      scenarios = {"helix", "helix-climb", "aerodrome", "adaptive-yaw", "adaptive-altitude"};
    if (scenarios.empty()) {
      o.scenarios = cfg.scenarios;
    } else {
      for (const std::string& s : scenarios) o.scenarios.push_back(tools::scenario_argument(s));
    }
    for (const Scenario& s : o.scenarios) {
      tools::check_run_size(cfg.mission.simulation, s,
                            scenarios.empty() ? config_path : std::string("--scenario"));
    }
    for (const Scenario& s : o.scenarios)
      if (s.kind != ScenarioKind::kQuadrotor)
        throw InputError("--scenario: \"" + s.name + "\" is a single-state example, not compared");
    if (controllers.empty() && tuned.empty()) controllers = {"pid", "backstepping", "adaptive"};
    for (const std::string& c : controllers) {
      ComparisonEntry e;
      tools::select_controller(c, o.base, false);
      e.controller = o.base.controller.kind;
      e.label = c;
      e.source = "defaults";
      o.entries.push_back(e);
    }
    for (const std::string& file : tuned) {
      const nlohmann::json doc = read_json_file(file);
      ControllerKind kind = ControllerKind::kPid;
      const nlohmann::json* c = nullptr;
      if (doc.is_object() && doc.contains("controller")) c = &doc["controller"];
      if (c && c->is_object() && c->contains("type")) c = &(*c)["type"];
      if (!c || !c->is_string() || !parse_controller_name(c->get<std::string>(), &kind))
        throw InputError(file + ": /controller: expected the controller the gains are for");
      ComparisonEntry e;
      e.controller = kind;
      e.gains = parse_gains(doc, file, kind, ScenarioKind::kQuadrotor);
      e.label = std::string(controller_name(kind)) + " (" +
                std::filesystem::path(file).stem().string() + ")";
      e.source = file;
      o.entries.push_back(e);
    }
    o.keep_runs = keep_runs;
    RobustOptions& r = o.robust;
    r.samples = samples;
    r.seed = seed;
    spreads.apply(r);
    tools::check_batch_size(o.base.simulation, o.scenarios,
                            static_cast<double>(o.entries.size()) * (samples + 1.0),
                            "quadtune-bench: the comparison");
    // A cell (entry x scenario) keeps its statistics for the whole run: their number is bounded.
    constexpr double kMaxCells = 1e5;
    if (static_cast<double>(o.entries.size()) * static_cast<double>(o.scenarios.size()) > kMaxCells)
      throw InputError("quadtune-bench: " + std::to_string(o.entries.size()) + " controller(s) x " +
                       std::to_string(o.scenarios.size()) +
                       " scenario(s) is more than the 100000 cells a comparison holds");
    if (!out_path.empty()) check_output_directory(out_path);  // before the batch, not after
    threads = tools::usable_threads(threads, "quadtune-bench");
    omp_set_num_threads(threads);
    tools::install_signal_policy(&g_interrupted);
    // The start line comes once every rank's handlers are in: a SIGINT from then on interrupts
    // every rank (none dies of it), and what each flew so far is kept.
    ranks.synchronize();
    if (ranks.root())
      std::fprintf(stderr,
                   "quadtune-bench: %zu controller(s) x %zu scenario(s) x %d plant(s), %d rank(s) "
                   "x %d thread(s)\n",
                   o.entries.size(), o.scenarios.size(), samples + 1, ranks.size(), threads);
    tools::ProgressLine line(progress && ranks.root());
    const auto t0 = std::chrono::steady_clock::now();
    auto on_flight = [&](int done, int total) {
      const double el =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      line.update_batch(done, total, el);
    };
    // Under MPI every rank flies its share of each block with its OpenMP threads and rank 0
    // folds them in the fixed order: the result equals the one-process run.
    ComparisonResult result;
    try {
      result = run_comparison(o, on_flight, &g_interrupted, tools::comparison_processes(ranks));
    } catch (const std::exception& e) {
      if (ranks.size() == 1) throw;
      ranks.fail("quadtune-bench", std::string("internal error: ") + e.what(),
                 tools::kExitInternal);
    }
    if (!ranks.root()) return g_interrupted.load() ? tools::kExitInterrupted : tools::kExitOk;
    line.finish();
    const std::string report = comparison_report(o, result, threads).dump(2) + "\n";
    AtomicOutputs outputs;
    if (!out_path.empty()) outputs.add(out_path, report);
    outputs.commit();
    if (out_path.empty()) std::cout << report;
    std::fprintf(
        stderr,
        "quadtune-bench: %zu simulations in %.2f s (%.1f /s, %d rank(s) x %d threads)%s%s%s\n",
        result.simulations, result.elapsed_s,
        result.elapsed_s > 0 ? result.simulations / result.elapsed_s : 0.0, ranks.size(), threads,
        result.interrupted ? ", interrupted" : "", out_path.empty() ? "" : " -> ",
        out_path.c_str());
    return result.interrupted ? tools::kExitInterrupted : tools::kExitOk;
  });
}
