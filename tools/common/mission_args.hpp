// Options every tool reads the same way: the controller, scenarios given by name or file, and
// gains from the config and from --gains (a gains object, a config fragment or a tune report).
#pragma once

#include <cmath>
#include <cstdio>

#include <string>
#include <vector>

#include "quadtune/io/config.hpp"
#include "quadtune/io/files.hpp"
#include "quadtune/io/params_file.hpp"
#include "quadtune/sim/mission.hpp"

namespace quadtune::tools {

// A built-in scenario name, or a scenario JSON file (ends in .json).
inline Scenario scenario_argument(const std::string& s) {
  const bool is_file = s.size() > 5 && s.substr(s.size() - 5) == ".json";
  return is_file ? parse_scenario(read_json_file(s), s, "")
                 : parse_scenario(nlohmann::json(s), "--scenario", "");
}

// Refuses a run of more than kMaxStepsPerRun integration steps, saying how much was asked and
// where the scenario came from (`source`: a file, or the option that named it).
inline void check_run_size(const SimulationOptions& sim, const Scenario& s,
                           const std::string& source) {
  const double steps = s.duration_s / sim.dt_s;
  if (steps > kMaxStepsPerRun) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  ": %.10g s at dt_s = %.3g s is %.0f integration steps per run; the limit is %.0f",
                  s.duration_s, sim.dt_s, std::ceil(steps), kMaxStepsPerRun);
    throw InputError(source + ": scenario " + quoted_input(s.name) + buf);
  }
}

// Refuses a batch of `runs` runs of the given scenarios (each flown `per_scenario` times, e.g. on
// every plant) of more than kMaxStepsPerBatch integration steps, saying how much was asked.
inline void check_batch_size(const SimulationOptions& sim, const std::vector<Scenario>& scenarios,
                             double per_scenario, const char* what) {
  double steps = 0.0;
  for (const Scenario& s : scenarios) steps += s.duration_s / sim.dt_s * per_scenario;
  if (steps > kMaxStepsPerBatch) {
    char buf[240];
    std::snprintf(buf, sizeof buf,
                  "%s: %zu scenario(s) x %.6g flight(s) each is %.3g integration steps; the "
                  "limit is %.3g",
                  what, scenarios.size(), per_scenario, steps, kMaxStepsPerBatch);
    throw InputError(buf);
  }
}

// --controller NAME onto m (empty: keep the config's).
inline void select_controller(const std::string& name, Mission& m, bool allow_empty = true) {
  if (name.empty() && !allow_empty) throw InputError("--controller: an empty controller name");
  if (!name.empty() && !parse_controller_name(name, &m.controller.kind))
    throw InputError("--controller: unknown controller " + quoted_input(name) + " (expected " +
                     controller_names_help() + ")");
}

// Whether m flies the px4 law (the one law whose gains are PX4 parameters).
inline bool flies_px4(const Mission& m) {
  return m.scenario.kind == ScenarioKind::kQuadrotor &&
         law_name(m.controller.kind, m.scenario.kind) == Px4Law::kName;
}

// The px4 law's gains from a vehicle's parameter file (--gains FILE.params); the parameters it
// does not use are named once on stderr.
inline std::vector<std::pair<std::string, double>> params_file_gains(const std::string& path,
                                                                     const Mission& m) {
  if (!flies_px4(m))
    throw InputError(path + ": a .params file holds PX4 parameters, for --controller px4");
  std::vector<std::string> ignored;
  auto gains = px4_gains_from_params(parse_params_text(read_input_file(path), path),
                                     mission_gains(m), path, &ignored);
  if (!ignored.empty()) {
    std::string list;
    for (std::size_t i = 0; i < ignored.size() && i < 12; ++i) list += (i ? ", " : "") + ignored[i];
    if (ignored.size() > 12) list += ", ...";
    std::fprintf(stderr, "%s: %zu parameter(s) the px4 law does not use, ignored: %s\n",
                 path.c_str(), ignored.size(), list.c_str());
  }
  return gains;
}

// The gains of a px4 mission as a parameter file (--export-params FILE.params).
inline std::string export_params(const std::string& path, const Mission& m, const NamedGains& gains,
                                 const std::string& comment) {
  if (!flies_px4(m)) throw InputError("--export-params: PX4 parameters are the px4 law's gains");
  if (!is_params_path(path))
    throw InputError("--export-params: " + path + ": expected FILE.params");
  return px4_params_text(gains, comment);
}

// The config's gains, then those of --gains FILE over them. Read once controller and scenario
// are final: gain names depend on both.
inline void load_gains(const Config& cfg, const std::string& config_path,
                       const std::string& gains_path, Mission& m) {
  m.gains = cfg.gains_json.is_null() ? decltype(m.gains){}
                                     : parse_gains(cfg.gains_json, config_path, m.controller.kind,
                                                   m.scenario.kind, "/gains");
  if (gains_path.empty()) return;
  for (auto& g : is_params_path(gains_path) ? params_file_gains(gains_path, m)
                                            : parse_gains(read_json_file(gains_path), gains_path,
                                                          m.controller.kind, m.scenario.kind)) {
    bool replaced = false;
    for (auto& existing : m.gains)
      if (existing.first == g.first) existing.second = g.second, replaced = true;
    if (!replaced) m.gains.push_back(g);
  }
}

// The mission quadtune-sim flies for a config and its command line: the controller, at most one
// scenario (name or file), the examples' own law when no controller is named, the gains.
inline Mission sim_mission(const Config& cfg, const std::string& config_path,
                           const std::string& controller, const std::vector<std::string>& scenarios,
                           const std::string& gains_path) {
  Mission m = cfg.mission;
  select_controller(controller, m);
  if (scenarios.size() > 1)
    throw InputError("--scenario: quadtune-sim flies one scenario (quadtune-bench runs batches)");
  if (!scenarios.empty()) m.scenario = scenario_argument(scenarios.front());
  check_run_size(m.simulation, m.scenario,
                 !scenarios.empty()    ? "--scenario " + quoted_input(scenarios.front())
                 : config_path.empty() ? std::string("the default")
                                       : config_path);
  if (controller.empty() && !cfg.controller_given && m.scenario.kind != ScenarioKind::kQuadrotor)
    m.controller.kind = default_controller(m.scenario.kind);  // the examples' own adaptive law
  if (!controller_flies(m.controller.kind, m.scenario))
    throw InputError((controller.empty() ? config_path + ": /controller" : "--controller") +
                     ": the " + std::string(controller_name(m.controller.kind)) +
                     " controller cannot fly scenario " + quoted_input(m.scenario.name) +
                     " (it is flown by --controller adaptive)");
  load_gains(cfg, config_path, gains_path, m);
  return m;
}

// What quadtune-linearize analyses for a config and its command line: the mission (controller,
// at most one scenario, gains) and the plant — the nominal vehicle, or the scenario's plant when
// a scenario is named on the command line.
struct LinearizeJob {
  Mission mission;
  QuadrotorPlant plant;
};

inline LinearizeJob linearize_job(const Config& cfg, const std::string& config_path,
                                  const std::string& controller, const std::string& scenario,
                                  const std::string& gains_path) {
  Mission m = cfg.mission;
  select_controller(controller, m);
  if (!scenario.empty()) m.scenario = scenario_argument(scenario);
  if (m.scenario.kind != ScenarioKind::kQuadrotor)
    throw InputError("--scenario: " + quoted_input(m.scenario.name) +
                     " is not a quadrotor scenario");
  load_gains(cfg, config_path, gains_path, m);
  if (m.controller.drive.ideal_rotors)
    throw InputError("controller.ideal_rotors: the closed loop is linearized with rotor dynamics");
  QuadrotorPlant plant =
      scenario.empty() ? QuadrotorPlant::nominal(m.vehicle) : make_plant(m.vehicle, m.scenario);
  return {std::move(m), std::move(plant)};
}

}  // namespace quadtune::tools
