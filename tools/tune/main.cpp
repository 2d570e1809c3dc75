// quadtune-tune: tunes the free gains of a controller on one or more scenarios, optionally
// robust over sampled plants and under constraints, and validates them on scenarios it did not
// tune on → tune report JSON (and the best gains as a config fragment). With no arguments: the
// thesis PID on the default training set (tune/default_tuning.hpp) under the default limits
// (peak tilt, phase and gain margins), nlopt:AUGLAG around LN_BOBYQA, validated on the other
// thesis scenarios.
#include <omp.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "common/mission_args.hpp"
#include "common/progress_line.hpp"
#include "common/robust_args.hpp"
#include "common/tool_main.hpp"
#include "quadtune/io/tune_config.hpp"
#include "quadtune/io/tune_report.hpp"
#include "quadtune/tune/default_tuning.hpp"
#include "quadtune/tune/validation.hpp"

using namespace quadtune;

namespace {

std::atomic<bool> g_interrupted{false};

std::vector<std::string> split_commas(const std::vector<std::string>& items) {
  std::vector<std::string> out;
  for (const std::string& item : items) {
    std::stringstream ss(item);
    bool any = false;
    for (std::string part; std::getline(ss, part, ',');) {
      if (part.empty())
        throw InputError("--free: \"" + item.substr(0, 40) + "\": an empty gain name");
      out.push_back(part);
      any = true;
    }
    if (!any || item.back() == ',')
      throw InputError("--free: \"" + item.substr(0, 40) + "\": an empty gain name");
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "quadtune-tune: tune a controller's gains in simulation (NLopt, Ceres or Ipopt).\n"
      "With no arguments it tunes the thesis PID on aerodrome, helix and adaptive-yaw under\n"
      "peak tilt <= 35 deg, PM >= 30 deg and |GM| >= 6 dB on every loop, and validates the\n"
      "result on the other thesis scenarios.",
      "quadtune-tune"};
  std::string config_path, controller, gains_path, out_path, gains_out, optimizer, aggregate,
      limits;
  std::vector<std::string> scenarios, free, constraints, validate_args;
  bool no_validate = false;
  int threads = omp_get_max_threads(), max_evals = 0, samples = -1;
  double max_time = -1.0;
  unsigned long seed = 0;
  bool progress = false;
  tools::RobustSpreadArgs spreads;
  app.add_option("--config", config_path, "configuration JSON (vehicle, controller, tuning, ...)");
  app.add_option("--controller", controller, "pid | backstepping | adaptive");
  app.add_option("--scenario", scenarios,
                 "train on this scenario (name or JSON file); repeat for several "
                 "(default: aerodrome, helix, adaptive-yaw)");
  app.add_option("--validate", validate_args,
                 "also fly this scenario (name or JSON file), not tuned on; repeatable "
                 "(default: the thesis scenarios not trained on)");
  app.add_flag("--no-validate", no_validate, "fly no validation scenarios");
  app.add_option("--gains", gains_path, "starting gains: a gains object or a tune report");
  app.add_option("--out", out_path, "write the tune report here (default: stdout)");
  app.add_option("--gains-out", gains_out, "write the best gains here as a config fragment");
  auto* optimizer_opt =
      app.add_option("--optimizer", optimizer,
                     "nlopt:<ALGORITHM> (e.g. nlopt:LN_BOBYQA, nlopt:GN_CRS2_LM, nlopt:LD_SLSQP), "
                     "ceres or ipopt");
  app.add_option("--max-evals", max_evals, "evaluation budget (default 1000, at most 1e7)")
      ->check(tools::integer_in(1, 10000000));
  app.add_option("--max-time", max_time, "wall-clock budget [s] (default: none)")
      ->check(tools::number_in(0.0, 1e7));
  app.add_option("--free", free, "gains the tuner may move (comma-separated or repeated)");
  app.add_option("--constraint", constraints,
                 "e.g. max_tilt_deg<=30 or saturation_fraction<=0.05 (repeatable; added to the "
                 "default limits, replacing one on the same quantity)");
  app.add_option("--limits", limits,
                 "default: peak tilt <= 35 deg, PM >= 30 deg, |GM| >= 6 dB on every loop; "
                 "none: no limits but --constraint");
  app.add_option("--threads", threads, "OpenMP threads (default: all)")
      ->check(tools::integer_in(1, tools::kMaxThreads));
  auto* seed_opt = app.add_option("--seed", seed, "seed of the plant samples and of NLopt")
                       ->check(tools::integer_in(0, tools::kMaxSeed));
  app.add_option("--samples", samples, "robust tuning: sampled plants besides the nominal one")
      ->check(tools::integer_in(0, 100000));
  app.add_option("--aggregate", aggregate,
                 "mean | worst: over the scenarios (relative to the start) and over the plants");
  spreads.add_to(app);
  app.add_flag("--progress", progress, "show the progress line even when stderr is no terminal");
  app.footer(
      "The cost J is the weighted sum over scenarios of time-averaged ITAE, ISE, IAE of position\n"
      "and yaw error, effort, saturation and peak tilt (see README). Exit codes: 0 ok, 1 internal\n"
      "error, 2 bad input (nothing written), 130 interrupted (the best so far is written).");

  return tools::run_tool(app, argc, argv, [&]() -> int {
    Config cfg = config_path.empty() ? default_config()
                                     : parse_config(read_json_file(config_path), config_path);
    Mission& m = cfg.mission;
    tools::select_controller(controller, m);
    std::vector<Scenario> list = cfg.scenarios;
    if (!scenarios.empty()) {
      list.clear();
      for (const std::string& s : scenarios) list.push_back(tools::scenario_argument(s));
    } else if (!cfg.scenarios_given) {
      list.clear();
      for (const std::string& s : default_training_scenarios())
        list.push_back(*builtin_scenario(s));
    }
    for (const Scenario& s : list)
      if (s.kind != ScenarioKind::kQuadrotor)
        throw InputError("--scenario: \"" + s.name +
                         "\" is a single-state example; quadtune-tune tunes quadrotor controllers");
    m.scenario = list.front();
    tools::load_gains(cfg, config_path, gains_path, m);

    TuningSettings settings;
    settings.problem.base = m;
    for (const Scenario& s : list) settings.problem.scenarios.push_back({s, 1.0});
    if (!cfg.tuning.is_null()) parse_tuning(cfg.tuning, config_path, "/tuning", &settings);
    GainTuningOptions& problem = settings.problem;
    OptimizerOptions& opt = settings.optimizer;
    std::string why;
    const bool optimizer_named = optimizer_opt->count() > 0;
    if (optimizer_named && !parse_optimizer(optimizer, &opt, &why))
      throw InputError("--optimizer: " + why);
    settings.optimizer_given = settings.optimizer_given || optimizer_named;
    if (max_evals > 0) opt.max_evaluations = max_evals;
    if (max_time >= 0.0) opt.max_time_s = max_time;
    if (!free.empty()) problem.free = split_commas(free);
    if (seed_opt->count() > 0) opt.seed = problem.robust.seed = seed;
    if (samples >= 0) problem.robust.samples = samples;
    if (!aggregate.empty()) {
      if (aggregate != "mean" && aggregate != "worst")
        throw InputError("--aggregate: expected mean or worst, got \"" + aggregate + "\"");
      problem.robust.aggregate =
          aggregate == "mean" ? RobustAggregate::kMean : RobustAggregate::kWorst;
    }
    spreads.apply(problem.robust);
    for (const std::string& text : constraints) {
      ConstraintSpec c;
      if (!parse_constraint(text, &c, &why)) throw InputError("--constraint: " + why);
      problem.constraints.push_back(c);
    }
    if (!aggregate.empty()) problem.scenario_aggregate = problem.robust.aggregate;
    if (!limits.empty()) {
      if (limits != "default" && limits != "none")
        throw InputError("--limits: expected default or none, got \"" + limits + "\"");
      settings.default_limits = limits == "default";
    }
    // Margins need the rotor dynamics; with ideal rotors the default limits keep the tilt only.
    if (settings.default_limits) {
      std::vector<ConstraintSpec> defaults = default_limits();
      if (m.controller.drive.ideal_rotors) defaults.resize(1);
      problem.constraints = merge_constraints(defaults, problem.constraints);
    }
    // A constrained problem with no optimizer named gets one that honours the constraints.
    if (!settings.optimizer_given && !problem.constraints.empty()) opt.algorithm = "AUGLAG";
    // Gradient back ends need a scale whose derivative does not vanish at a zero gain.
    problem.variable_scale =
        opt.uses_gradient() ? VariableScale::kLinear : VariableScale::kSquareRoot;
    std::vector<Scenario> validation = settings.validation;
    if (!validate_args.empty()) {
      validation.clear();
      for (const std::string& v : validate_args) {
        Scenario sc = tools::scenario_argument(v);
        if (sc.kind != ScenarioKind::kQuadrotor)
          throw InputError("--validate: \"" + sc.name + "\" is a single-state example");
        validation.push_back(std::move(sc));
      }
    } else if (!settings.validation_given) {
      std::vector<std::string> trained;
      for (const Scenario& s : list) trained.push_back(s.name);
      for (const std::string& name : default_validation_scenarios(trained))
        validation.push_back(*builtin_scenario(name));
    }
    if (no_validate) validation.clear();
    for (const Scenario& s : list) tools::check_run_size(m.simulation, s);
    for (const Scenario& s : validation) tools::check_run_size(m.simulation, s);
    if (!validate(problem, &why)) throw InputError("tuning: " + why);
    GainProblem tuning(problem);
    if (!check_compatible(opt, tuning, &why)) throw InputError("--optimizer: " + why);

    omp_set_num_threads(threads);
    tools::install_signal_policy(&g_interrupted);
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
        "quadtune-tune: %s, %zu free gains, %zu scenario(s) x %zu plant(s), %s, %d thread(s)\n",
        std::string(law_name(m.controller.kind, ScenarioKind::kQuadrotor)).c_str(),
        tuning.free_names().size(), problem.scenarios.size(), tuning.plants().size(),
        opt.name().c_str(), threads);
    TuneOutcome outcome;
    outcome.problem = &tuning;
    outcome.optimizer = opt;
    outcome.threads = threads;
    outcome.result = optimize(tuning, opt, control);
    line.finish();
    // Verify: every case at the start and the best point, and each scenario flown by
    // quadtune-sim's own path (run_mission) for the sim-style metrics.
    const OptimizerResult& r = outcome.result;
    const std::vector<double> z0 = tuning.start();
    outcome.initial = tuning.evaluate(z0.data());
    outcome.best = tuning.evaluate(r.best_x.data());
    const NamedGains best = tuning.gains_at(r.best_x.data());
    for (const TuningScenario& ts : problem.scenarios) {
      Mission flown = m;
      flown.scenario = ts.scenario;
      outcome.initial_runs.push_back(run_mission(flown));
      flown.gains.clear();
      for (const GainSpec& g : best.specs()) flown.gains.emplace_back(g.name, g.value);
      outcome.best_runs.push_back(run_mission(flown));
    }
    if (!m.controller.drive.ideal_rotors) {
      outcome.initial_analysis = tuning.analyze(z0.data());
      outcome.best_analysis = tuning.analyze(r.best_x.data());
    }
    outcome.validation = validate_gains(m, tuning.plants(), validation, tuning.start_gains(), best);
    const std::string report = tune_report(outcome).dump(2) + "\n";
    AtomicOutputs outputs;  // the report and the fragment appear together or not at all
    if (!gains_out.empty())
      outputs.add(gains_out, gains_fragment(m.controller.kind, best).dump(2) + "\n");
    if (!out_path.empty()) outputs.add(out_path, report);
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
                 "quadtune-tune: J %.6g -> %.6g (%.1f %% lower) in %d evaluations, %.2f s, %s; "
                 "best gains fly %zu/%zu scenario(s)%s%s\n",
                 r.start_cost, r.best_cost, 100.0 * (1.0 - r.best_cost / r.start_cost),
                 r.evaluations, r.elapsed_s, termination_name(r.termination),
                 outcome.best_runs.size() - failed, outcome.best_runs.size(),
                 out_path.empty() ? "" : " -> ", out_path.c_str());
    return r.termination == Termination::kInterrupted ? tools::kExitInterrupted : tools::kExitOk;
  });
}
