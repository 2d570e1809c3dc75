#include "quadtune/io/tune_report.hpp"

#include "quadtune/io/linearize_report.hpp"
#include "quadtune/io/sim_report.hpp"
#include "quadtune/io/tune_config.hpp"
#include "quadtune/tune/gradient_kernels.hpp"

namespace quadtune {
namespace {

using ojson = nlohmann::ordered_json;

ojson flight_json(const QuadrotorRun& run) {
  const RunStatus& st = run.status;
  return {{"failed", st.failed},
          {"failure_time_s", st.failed ? ojson(st.failure_time_s) : ojson(nullptr)},
          {"metrics", metrics_to_json(run.metrics)}};
}

ojson flights(const GainProblem& p, const std::vector<QuadrotorRun>& runs) {
  ojson out = ojson::object();
  for (size_t s = 0; s < runs.size(); ++s)
    out[p.options().scenarios[s].scenario.name] = flight_json(runs[s]);
  return out;
}

ojson validation_json(const std::vector<ScenarioValidation>& v) {
  ojson out = ojson::array();
  for (const ScenarioValidation& s : v) {
    ojson plants = ojson::array();
    for (const ValidationFlight& f : s.flights)
      plants.push_back({{"plant", f.plant},
                        {"regressed", f.regressed},
                        {"why", f.why},
                        {"initial", flight_json(f.initial)},
                        {"best", flight_json(f.best)}});
    out.push_back({{"scenario", s.scenario.name},
                   {"regressed", s.regressed},
                   {"initial", flight_json(s.flights.front().initial)},
                   {"best", flight_json(s.flights.front().best)},
                   {"plants", plants}});
  }
  return out;
}

ojson cases_json(const GainProblem& p, const GainEvaluation& e) {
  ojson cases = ojson::array();
  for (const CaseResult& c : e.cases)
    cases.push_back({{"scenario", p.options().scenarios[c.scenario].scenario.name},
                     {"plant", c.plant},
                     {"cost", c.cost},
                     {"failed", c.failed},
                     {"position_rms_m", c.position_rms_m},
                     {"max_tilt_deg", c.terms.max_tilt_deg}});
  if (p.options().base.vehicle.sensing.noisy())
    for (size_t i = 0; i < e.cases.size(); ++i)
      cases[i]["command_jitter"] = e.cases[i].terms.command_jitter;
  return {{"scenario_mean", e.scenario_mean},
          {"scenario_worst", e.scenario_worst},
          {"scenario_relative", e.scenario_relative},
          {"failures", e.failures},
          {"cases", cases}};
}

}  // namespace

ojson margins_json(const LoopAnalysis& a) {
  ojson loops = ojson::array();
  for (const BrokenLoop& b : a.loops) loops.push_back(loop_to_json(b, false));
  return {{"stable", a.stable},
          {"max_real_eigenvalue", a.eigenvalues.front().real()},
          {"loops", loops},
          {"multiloop_disk_margin_alpha", a.multiloop.alpha}};
}

ojson gains_fragment(ControllerKind kind, const NamedGains& gains) {
  return {{"schema", "quadtune.config/1"},
          {"controller", {{"type", controller_name(kind)}}},
          {"gains", gains_to_json(gains)}};
}

ojson tune_report(const TuneOutcome& o) {
  const GainProblem& p = *o.problem;
  const GainTuningOptions& opt = p.options();
  const OptimizerResult& r = o.result;
  ojson scenarios = ojson::array();
  for (const TuningScenario& s : opt.scenarios)
    scenarios.push_back({{"name", s.scenario.name}, {"weight", s.weight}});
  const CostWeights& w = opt.weights;
  const RobustOptions& ro = opt.robust;
  ojson plants = ojson::array();
  for (const PlantSample& s : p.plants()) plants.push_back(describe(s));
  const bool uses_gradient = o.optimizer.uses_gradient();
  ojson constraints = ojson::array();
  for (size_t k = 0; k < opt.constraints.size(); ++k) {
    const ConstraintSpec& c = opt.constraints[k];
    const double v = k < r.best_constraints.size() ? r.best_constraints[k] : 0.0;
    constraints.push_back({{"name", c.name},
                           {"sense", c.at_most ? "<=" : ">="},
                           {"bound", c.bound},
                           {"value", v},
                           {"met", constraint_violation(c, v) <= 1e-6}});
  }
  ojson history = ojson::array();
  for (const HistoryEntry& h : r.history) history.push_back({h.evaluation, h.cost, h.best_so_far});
  ojson free = ojson::array();
  for (const std::string& f : p.free_names()) free.push_back(f);
  const ControllerKind kind = opt.base.controller.kind;
  ojson weights = {{"position_itae", w.position_itae},
                   {"position_ise", w.position_ise},
                   {"position_iae", w.position_iae},
                   {"yaw_itae", w.yaw_itae},
                   {"yaw_ise", w.yaw_ise},
                   {"yaw_iae", w.yaw_iae},
                   {"effort", w.effort},
                   {"saturation", w.saturation},
                   {"max_tilt_deg", w.max_tilt_deg}};
  // Counted only where the vehicle's sensors are noisy.
  if (opt.base.vehicle.sensing.noisy()) weights["command_jitter"] = w.command_jitter;
  weights["failure_penalty"] = w.failure_penalty;
  return {
      {"schema", kTuneSchema},
      {"controller", controller_name(kind)},
      {"law", law_name(kind, ScenarioKind::kQuadrotor)},
      {"scenarios", scenarios},
      {"optimizer", o.optimizer.name()},
      {"seed", o.optimizer.seed},
      {"threads", o.threads},
      {"evaluations", r.evaluations},
      {"elapsed_s", r.elapsed_s},
      {"termination", {{"reason", termination_name(r.termination)}, {"message", r.message}}},
      {"gradient", !uses_gradient       ? "none"
                   : p.exact_gradient() ? "jet"
                                        : "central-difference"},
      // The kernel the Jets flew in on this process's processor (gradient_kernels.hpp; every
      // kernel gives the same bits), null without Jet gradients.
      {"gradient_kernel",
       uses_gradient && p.exact_gradient() ? ojson(gradient_kernel_isa()) : ojson(nullptr)},
      {"free", free},
      {"objective",
       {{"weights", weights},
        {"robust",
         {{"samples", ro.samples},
          {"seed", ro.seed},
          {"mass", ro.mass},
          {"inertia", ro.inertia},
          {"drag", ro.drag},
          {"lift", ro.lift},
          {"rotor", ro.rotor},
          {"weak_motor", ro.weak_motor},
          {"aggregate", ro.aggregate == RobustAggregate::kMean ? "mean" : "worst"}}},
        {"plants", plants},
        {"scenario_aggregate", opt.scenario_aggregate == RobustAggregate::kMean ? "mean" : "worst"},
        {"normalised", p.normalised()}}},
      {"initial",
       {{"gains", gains_to_json(p.start_gains())},
        {"cost", o.initial.cost},
        {"metrics", flights(p, o.initial_runs)},
        {"margins", o.initial_analysis ? margins_json(*o.initial_analysis) : ojson(nullptr)},
        {"robust", cases_json(p, o.initial)}}},
      {"best",
       {{"gains", gains_to_json(p.gains_at(r.best_x.data()))},
        {"cost", r.best_cost},
        {"feasible", r.feasible},
        {"metrics", flights(p, o.best_runs)},
        {"margins", o.best_analysis ? margins_json(*o.best_analysis) : ojson(nullptr)},
        {"robust", cases_json(p, o.best)}}},
      {"constraints", constraints},
      {"history", history},
      {"validation", validation_json(o.validation)},
      {"regressed", any_regressed(o.validation)}};
}

}  // namespace quadtune
