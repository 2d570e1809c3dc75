// A tuning job as quadtune-tune runs it, shared by the command line and the Python module
// (python/): the config and the command line's additions → the problem, the optimizer options,
// the training and validation scenarios; then the run and its verification → TuneOutcome (the
// tune report's content).
#pragma once

#include <atomic>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/mission_args.hpp"
#include "common/robust_args.hpp"
#include "quadtune/io/tune_config.hpp"
#include "quadtune/io/tune_report.hpp"
#include "quadtune/tune/default_tuning.hpp"
#include "quadtune/tune/validation.hpp"

namespace quadtune::tools {

// What the command line adds to a config (each empty or unset: the config's, or the default).
struct TuneArgs {
  std::string controller, gains_path, limits, aggregate;
  std::optional<std::string> optimizer;
  std::vector<std::string> scenarios, validate, free, constraints;
  bool no_validate = false;
  int max_evals = 0;       // 0: unset
  double max_time = -1.0;  // < 0: unset
  std::optional<unsigned long> seed;
  int samples = -1;  // < 0: unset
  RobustSpreadArgs spreads;
};

struct TuneJob {
  Mission mission;  // controller, vehicle, gains to start from
  std::vector<Scenario> training, validation;
  GainTuningOptions problem;
  OptimizerOptions optimizer;
};

inline std::vector<std::string> split_commas(const std::vector<std::string>& items) {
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

// The job of `cfg` (read from config_path; "" for the embedded default) with the additions a.
inline TuneJob prepare_tune(Config cfg, const std::string& config_path, const TuneArgs& a) {
  TuneJob job;
  Mission& m = cfg.mission;
  select_controller(a.controller, m);
  std::vector<Scenario> list = cfg.scenarios;
  if (!a.scenarios.empty()) {
    list.clear();
    for (const std::string& s : a.scenarios) list.push_back(scenario_argument(s));
  } else if (!cfg.scenarios_given) {
    list.clear();
    for (const std::string& s : default_training_scenarios()) list.push_back(*builtin_scenario(s));
  }
  for (const Scenario& s : list)
    if (s.kind != ScenarioKind::kQuadrotor)
      throw InputError("--scenario: \"" + s.name +
                       "\" is a single-state example; quadtune-tune tunes quadrotor controllers");
  m.scenario = list.front();
  load_gains(cfg, config_path, a.gains_path, m);

  TuningSettings settings;
  settings.problem.base = m;
  for (const Scenario& s : list) settings.problem.scenarios.push_back({s, 1.0});
  if (!cfg.tuning.is_null()) parse_tuning(cfg.tuning, config_path, "/tuning", &settings);
  GainTuningOptions& problem = settings.problem;
  OptimizerOptions& opt = settings.optimizer;
  std::string why;
  if (a.optimizer && !parse_optimizer(*a.optimizer, &opt, &why))
    throw InputError("--optimizer: " + why);
  settings.optimizer_given = settings.optimizer_given || a.optimizer.has_value();
  if (a.max_evals > 0) opt.max_evaluations = a.max_evals;
  if (a.max_time >= 0.0) opt.max_time_s = a.max_time;
  if (!a.free.empty()) problem.free = split_commas(a.free);
  if (a.seed) opt.seed = problem.robust.seed = *a.seed;
  if (a.samples >= 0) problem.robust.samples = a.samples;
  if (!a.aggregate.empty()) {
    if (a.aggregate != "mean" && a.aggregate != "worst")
      throw InputError("--aggregate: expected mean or worst, got \"" + a.aggregate + "\"");
    problem.robust.aggregate =
        a.aggregate == "mean" ? RobustAggregate::kMean : RobustAggregate::kWorst;
  }
  a.spreads.apply(problem.robust);
  for (const std::string& text : a.constraints) {
    ConstraintSpec c;
    if (!parse_constraint(text, &c, &why)) throw InputError("--constraint: " + why);
    problem.constraints.push_back(c);
  }
  if (!a.aggregate.empty()) problem.scenario_aggregate = problem.robust.aggregate;
  if (!a.limits.empty()) {
    if (a.limits != "default" && a.limits != "none")
      throw InputError("--limits: expected default or none, got \"" + a.limits + "\"");
    settings.default_limits = a.limits == "default";
  }
  // Margins need the rotor dynamics; with ideal rotors the default limits keep the tilt only.
  if (settings.default_limits) {
    std::vector<ConstraintSpec> defaults = default_limits(tilt_limit_of(
        mission_gains(m), law_of(m.controller.kind, ScenarioKind::kQuadrotor).tilt_limit_gain));
    if (m.controller.drive.ideal_rotors) defaults.resize(1);
    problem.constraints = merge_constraints(defaults, problem.constraints);
  }
  // With no optimizer named: the law's own default, else (a constrained problem) one that
  // honours the constraints.
  const std::string_view law_optimizer =
      law_of(m.controller.kind, ScenarioKind::kQuadrotor).default_optimizer;
  if (!settings.optimizer_given && !law_optimizer.empty()) {
    if (!parse_optimizer(std::string(law_optimizer), &opt, &why))
      throw std::logic_error("the law's default optimizer: " + why);
  } else if (!settings.optimizer_given && !problem.constraints.empty()) {
    opt.algorithm = "AUGLAG";
  } else if (!settings.optimizer_given) {
    // Unconstrained: CMA-ES, its generations flown in lanes (docs/tuning.md has the
    // measurement over seeds that chose it).
    opt.backend = Backend::kCmaes;
    opt.local_algorithm.clear();
  }
  // Gradient back ends need a scale whose derivative does not vanish at a zero gain; CMA-ES
  // searches the square-root scale even when a gradient algorithm polishes its best.
  problem.variable_scale = opt.uses_gradient() && opt.backend != Backend::kCmaes
                               ? VariableScale::kLinear
                               : VariableScale::kSquareRoot;
  std::vector<Scenario> validation = settings.validation;
  if (!a.validate.empty()) {
    validation.clear();
    for (const std::string& v : a.validate) {
      Scenario sc = scenario_argument(v);
      if (sc.kind != ScenarioKind::kQuadrotor)
        throw InputError("--validate: " + quoted_input(sc.name) + " is a single-state example");
      validation.push_back(std::move(sc));
    }
  } else if (!settings.validation_given) {
    std::vector<std::string> trained;
    for (const Scenario& s : list) trained.push_back(s.name);
    for (const std::string& name : default_validation_scenarios(trained))
      validation.push_back(*builtin_scenario(name));
  }
  if (a.no_validate) validation.clear();
  const std::string source = config_path.empty() ? "--scenario" : config_path;
  for (const Scenario& s : list) check_run_size(m.simulation, s, source);
  for (const Scenario& s : validation) check_run_size(m.simulation, s, source);
  const double plants = problem.robust.samples + 1.0;
  check_batch_size(m.simulation, list, plants, "tuning: one evaluation");
  check_batch_size(m.simulation, validation, 2.0 * plants, "tuning: validation");
  if (!validate(problem, &why)) throw InputError("tuning: " + why);
  job.mission = m;
  job.training = std::move(list);
  job.validation = std::move(validation);
  job.problem = problem;
  job.optimizer = opt;
  return job;
}

// The validation every rank sets alike (rank 0 in run_tune, the serving ranks before serve()):
// the job's scenarios, stopped by `stop`.
inline void set_job_validation(GainProblem& tuning, const TuneJob& job,
                               const std::atomic<bool>* stop) {
  ValidationOptions checks;
  checks.stop = stop;
  tuning.set_validation(job.validation, checks);
}

// Runs the optimizer on `tuning` (built from job.problem) and verifies the result: every case
// at the start and the best point, each training scenario flown by quadtune-sim's own path, the
// margins at hover (with rotor dynamics) and the validation flights.
inline TuneOutcome run_tune(const TuneJob& job, GainProblem& tuning, int threads,
                            const RunControl& control) {
  TuneOutcome outcome;
  outcome.problem = &tuning;
  outcome.optimizer = job.optimizer;
  outcome.threads = threads;
  outcome.result = optimize(tuning, job.optimizer, control);
  const OptimizerResult& r = outcome.result;
  const std::vector<double> z0 = tuning.start();
  outcome.initial = tuning.evaluate(z0.data());
  outcome.best = tuning.evaluate(r.best_x.data());
  const NamedGains best = tuning.gains_at(r.best_x.data());
  for (const Scenario& s : job.training) {
    Mission flown = job.mission;
    flown.scenario = s;
    outcome.initial_runs.push_back(run_mission(flown));
    flown.gains.clear();
    for (const GainSpec& g : best.specs()) flown.gains.emplace_back(g.name, g.value);
    outcome.best_runs.push_back(run_mission(flown));
  }
  if (!job.mission.controller.drive.ideal_rotors) {
    outcome.initial_analysis = tuning.analyze(z0.data());
    outcome.best_analysis = tuning.analyze(r.best_x.data());
  }
  set_job_validation(tuning, job, control.interrupt);
  outcome.validation = tuning.validate(r.best_x.data());
  // A stop in any phase after the search marks the run interrupted too: its report then holds
  // the best gains and the scenarios verified before the stop.
  if (control.interrupt && control.interrupt->load() &&
      outcome.result.termination != Termination::kInterrupted) {
    outcome.result.termination = Termination::kInterrupted;
    outcome.result.message += "; interrupted while verifying the best gains (" +
                              std::to_string(outcome.validation.size()) + " of " +
                              std::to_string(job.validation.size()) +
                              " validation scenario(s) flown)";
  }
  return outcome;
}

}  // namespace quadtune::tools
