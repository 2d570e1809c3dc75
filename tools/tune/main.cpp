// quadtune-tune: tunes the free gains of a controller on one or more scenarios, optionally
// robust over sampled plants and under constraints, and validates them on scenarios it did not
// tune on → tune report JSON (and the best gains as a config fragment). With no arguments: the
// thesis PID on the default training set (tune/default_tuning.hpp) under the default limits
// (peak tilt, phase and gain margins), nlopt:AUGLAG around LN_BOBYQA, validated on the other
// thesis scenarios.
#include <omp.h>

#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "common/mission_args.hpp"
#include "common/mpi_batch.hpp"
#include "common/progress_line.hpp"
#include "common/robust_args.hpp"
#include "common/threads.hpp"
#include "common/tool_main.hpp"
#include "common/tune_job.hpp"
#include "quadtune/io/tune_config.hpp"
#include "quadtune/io/tune_report.hpp"
#include "quadtune/tune/default_tuning.hpp"
#include "quadtune/tune/validation.hpp"

using namespace quadtune;

namespace {

std::atomic<bool> g_interrupted{false};

}  // namespace

namespace {

// " (12.3 % lower)" for a cost that fell from a positive start; "" when no percentage means
// anything (a zero or non-finite start) or nothing changed.
std::string relative_change(double start, double best) {
  if (!(start > 0.0) || !std::isfinite(start) || !std::isfinite(best) || best == start) return "";
  char buf[48];
  const double pct = 100.0 * (best - start) / start;
  std::snprintf(buf, sizeof buf, " (%.1f %% %s)", std::abs(pct), pct < 0.0 ? "lower" : "higher");
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  // Under mpirun every rank parses the same command line; rank 0 alone speaks and writes.
  tools::Ranks ranks(&argc, &argv);
  CLI::App app{
      "quadtune-tune: tune a controller's gains in simulation (NLopt, Ceres or Ipopt).\n"
      "With no arguments it tunes the thesis PID on aerodrome, helix and adaptive-yaw under\n"
      "peak tilt <= 35 deg, PM >= 30 deg and |GM| >= 6 dB on every loop, and validates the\n"
      "result on the other thesis scenarios.",
      "quadtune-tune"};
  std::string config_path, out_path, gains_out, optimizer;
  tools::TuneArgs a;  // the command line's additions to the config, bound directly
  int threads = omp_get_max_threads();
  unsigned long seed = 0;
  bool progress = false;
  app.add_option("--config", config_path, "configuration JSON (vehicle, controller, tuning, ...)");
  std::string vehicle_arg;
  app.add_option("--vehicle", vehicle_arg,
                 "vehicle: thesis (default), x500, crazyflie, or a vehicle JSON file");
  app.add_option("--controller", a.controller,
                 "the controller to tune: " + controller_names_help());
  app.add_option("--scenario", a.scenarios,
                 "train on this scenario (name or JSON file); repeat for several "
                 "(default: aerodrome, helix, adaptive-yaw)");
  app.add_option("--validate", a.validate,
                 "also fly this scenario (name or JSON file), not tuned on; repeatable "
                 "(default: the thesis scenarios not trained on)");
  app.add_flag("--no-validate", a.no_validate, "fly no validation scenarios");
  app.add_option("--gains", a.gains_path,
                 "starting gains: a gains object, a tune report or a PX4 FILE.params (px4)");
  app.add_option("--out", out_path, "write the tune report here (default: stdout)");
  app.add_option("--gains-out", gains_out, "write the best gains here as a config fragment");
  std::string export_path;
  app.add_option("--export-params", export_path,
                 "write the best px4 gains as a QGroundControl FILE.params");
  auto* optimizer_opt =
      app.add_option("--optimizer", optimizer,
                     "cmaes (the unconstrained default), cmaes+nlopt:<LOCAL>, nlopt:<ALGORITHM> "
                     "(e.g. nlopt:LN_BOBYQA, nlopt:AUGLAG, nlopt:LD_SLSQP), ceres or ipopt");
  app.add_option("--max-evals", a.max_evals, "evaluation budget (default 1000, at most 1e7)")
      ->check(tools::integer_in(1, 10000000));
  app.add_option("--max-time", a.max_time, "wall-clock budget [s] (default: none)")
      ->check(tools::number_in(0.0, 1e7));
  app.add_option("--free", a.free, "gains the tuner may move (comma-separated or repeated)");
  app.add_option("--constraint", a.constraints,
                 "e.g. max_tilt_deg<=30 or saturation_fraction<=0.05 (repeatable; added to the "
                 "default limits, replacing one on the same quantity)");
  app.add_option("--limits", a.limits,
                 "default: peak tilt <= 35 deg, PM >= 30 deg, |GM| >= 6 dB on every loop; "
                 "none: no limits but --constraint");
  app.add_option("--threads", threads, "OpenMP threads (default: all)")
      ->check(tools::integer_in(1, tools::kMaxThreads));
  auto* seed_opt = app.add_option("--seed", seed, "seed of the plant samples and of NLopt")
                       ->check(tools::integer_in(0, tools::kMaxSeed));
  app.add_option("--samples", a.samples, "robust tuning: sampled plants besides the nominal one")
      ->check(tools::integer_in(0, 100000));
  app.add_option("--aggregate", a.aggregate,
                 "mean | worst: over the scenarios (relative to the start) and over the plants");
  a.spreads.add_to(app);
  app.add_flag("--progress", progress, "show the progress line even when stderr is no terminal");
  app.footer(
      "The cost J is the weighted sum over scenarios of time-averaged ITAE, ISE, IAE of position\n"
      "and yaw error, effort, saturation and peak tilt (see README). Exit codes: 0 ok, 1 internal\n"
      "error, 2 bad input (nothing written), 130 interrupted (the best so far is written).");

  return tools::run_tool(app, argc, argv, [&]() -> int {
    Config cfg = config_path.empty() ? default_config()
                                     : parse_config(read_json_file(config_path), config_path);
    if (!vehicle_arg.empty()) apply_vehicle_argument(cfg.mission, vehicle_arg);
    if (optimizer_opt->count() > 0) a.optimizer = optimizer;
    if (seed_opt->count() > 0) a.seed = seed;
    const tools::TuneJob job = tools::prepare_tune(std::move(cfg), config_path, a);
    const Mission& m = job.mission;
    const GainTuningOptions& problem = job.problem;
    const OptimizerOptions& opt = job.optimizer;
    std::string why;
    tools::RankFlightExchange exchange(ranks);  // outlives `tuning`, whose destructor uses it
    GainProblem tuning(problem);
    if (!check_compatible(opt, tuning, &why)) throw InputError("--optimizer: " + why);

    {  // the outputs' names and directories, before the tuning rather than after it
      AtomicOutputs preflight;
      for (const std::string& path : {gains_out, out_path, export_path})
        if (!path.empty()) preflight.add(path, "");
      if (!export_path.empty()) tools::export_params(export_path, m, mission_gains(m), "");
    }
    threads = tools::usable_threads(threads, "quadtune-tune");
    omp_set_num_threads(threads);
    tools::install_signal_policy(&g_interrupted);
    // Every rank's handlers are in before rank 0's start line says the run is under way (a
    // SIGINT from then on interrupts every rank, none dies of it).
    ranks.synchronize();
    // Under MPI rank 0 optimizes and the other ranks fly their share of every evaluation and of
    // the validation until it releases them (after run_tune, or when `tuning` goes out of scope
    // on rank 0).
    if (ranks.size() > 1) tuning.distribute(&exchange);
    if (!ranks.root()) {
      try {
        tools::set_job_validation(tuning, job, &g_interrupted);
        tuning.serve();
      } catch (const std::exception& e) {
        ranks.fail("quadtune-tune", std::string("internal error: ") + e.what(),
                   tools::kExitInternal);
      }
      return g_interrupted.load() ? tools::kExitInterrupted : tools::kExitOk;
    }
    tools::ProgressLine line(progress);
    double start_cost = 0.0;
    RunControl control;
    control.interrupt = &g_interrupted;
    control.on_progress = [&](const Progress& p) {
      if (p.evaluations == 1) start_cost = p.best_cost;
      line.update(p.evaluations, p.max_evaluations, p.best_cost, start_cost, p.elapsed_s);
    };
    std::fprintf(
        stderr,
        "quadtune-tune: %s, %zu free gains, %zu scenario(s) x %zu plant(s), %s, %d rank(s) x %d "
        "thread(s)\n",
        std::string(law_name(m.controller.kind, ScenarioKind::kQuadrotor)).c_str(),
        tuning.free_names().size(), problem.scenarios.size(), tuning.plants().size(),
        opt.name().c_str(), ranks.size(), threads);
    const TuneOutcome outcome = tools::run_tune(job, tuning, threads, control);
    tuning.release();
    line.finish();
    const OptimizerResult& r = outcome.result;
    const NamedGains best = tuning.gains_at(r.best_x.data());
    const std::string report = tune_report(outcome).dump(2) + "\n";
    AtomicOutputs outputs;  // the report and the fragment appear together or not at all
    if (!gains_out.empty())
      outputs.add(gains_out, gains_fragment(m.controller.kind, best).dump(2) + "\n");
    if (!out_path.empty()) outputs.add(out_path, report);
    if (!export_path.empty())
      outputs.add(export_path, tools::export_params(export_path, m, best,
                                                    "quadtune-tune: the best gains found"));
    outputs.commit();
    if (out_path.empty()) std::cout << report;
    int failed = 0;
    for (const QuadrotorRun& run : outcome.best_runs) failed += run.status.failed ? 1 : 0;
    for (const ScenarioValidation& v : outcome.validation)
      for (const ValidationFlight& f : v.flights)
        if (f.regressed)
          std::fprintf(stderr,
                       "quadtune-tune: validation: worse than the start on %s (plant %zu): %s\n",
                       v.scenario.name.c_str(), f.plant, f.why.c_str());
    if (!r.feasible)
      std::fprintf(stderr,
                   "quadtune-tune: no point met every constraint; the best is the least "
                   "infeasible (see constraints in the report)\n");
    std::fprintf(stderr,
                 "quadtune-tune: J %.6g -> %.6g%s in %d evaluations, %.2f s, %s; "
                 "best gains fly %zu/%zu scenario(s)%s%s\n",
                 r.start_cost, r.best_cost, relative_change(r.start_cost, r.best_cost).c_str(),
                 r.evaluations, r.elapsed_s, termination_name(r.termination),
                 outcome.best_runs.size() - failed, outcome.best_runs.size(),
                 out_path.empty() ? "" : " -> ", out_path.c_str());
    return r.termination == Termination::kInterrupted ? tools::kExitInterrupted : tools::kExitOk;
  });
}
