#include "quadtune/io/comparison_report.hpp"

#include <cmath>

#include "quadtune/io/sim_report.hpp"

namespace quadtune {
namespace {

using ojson = nlohmann::ordered_json;

ojson num(double v) {
  return std::isfinite(v) ? ojson(v) : ojson(nullptr);
}

ojson stat(const Statistic& s) {
  return {{"mean", num(s.mean)},
          {"worst", num(s.worst)},
          {"p50", num(s.p50)},
          {"p95", num(s.p95)},
          {"p99", num(s.p99)}};
}

}  // namespace

ojson comparison_report(const ComparisonOptions& o, const ComparisonResult& r, int threads) {
  ojson entries = ojson::array();
  for (const ComparisonEntry& e : o.entries) {
    Mission m = o.base;
    m.controller.kind = e.controller;
    m.gains = e.gains;
    entries.push_back({{"label", e.label},
                       {"controller", controller_name(e.controller)},
                       {"law", law_name(e.controller, ScenarioKind::kQuadrotor)},
                       {"gains_source", e.source},
                       {"gains", gains_to_json(mission_gains(m))}});
  }
  ojson scenarios = ojson::array();
  for (const Scenario& s : o.scenarios) scenarios.push_back(s.name);
  ojson results = ojson::array();
  for (const ComparisonCell& c : r.cells)
    results.push_back({{"entry", o.entries[c.entry].label},
                       {"controller", controller_name(o.entries[c.entry].controller)},
                       {"scenario", o.scenarios[c.scenario].name},
                       {"runs", c.runs},
                       {"failures", c.failures},
                       {"failure_rate", c.failure_rate},
                       {"itae", stat(c.itae)},
                       {"position_rms_m", stat(c.position_rms_m)},
                       {"yaw_rms_rad", stat(c.yaw_rms_rad)},
                       {"effort_voltage", stat(c.effort_voltage)},
                       {"max_tilt_deg", stat(c.max_tilt_deg)},
                       {"final_position_error_m", stat(c.final_position_error_m)},
                       {"saturation_fraction_mean", c.saturation_fraction_mean}});
  ojson runs = ojson::array();
  for (const ComparisonRun& x : r.runs)
    runs.push_back({{"entry", o.entries[x.entry].label},
                    {"scenario", o.scenarios[x.scenario].name},
                    {"plant", x.plant},
                    {"failed", x.failed},
                    {"failure_time_s", x.failed ? ojson(x.failure_time_s) : ojson(nullptr)},
                    {"itae", x.itae},
                    {"position_rms_m", x.position_rms_m},
                    {"yaw_rms_rad", x.yaw_rms_rad},
                    {"effort_voltage", x.effort_voltage},
                    {"max_tilt_deg", x.max_tilt_deg},
                    {"saturation_fraction", x.saturation_fraction},
                    {"final_position_error_m", x.final_position_error_m}});
  const RobustOptions& ro = o.robust;
  ojson report = {{"schema", kComparisonSchema},
                  {"entries", entries},
                  {"scenarios", scenarios},
                  {"plants", r.plant_count},
                  {"robust",
                   {{"samples", ro.samples},
                    {"mass", ro.mass},
                    {"inertia", ro.inertia},
                    {"drag", ro.drag},
                    {"lift", ro.lift},
                    {"rotor", ro.rotor},
                    {"weak_motor", ro.weak_motor}}},
                  {"seed", ro.seed},
                  {"threads", threads},
                  {"elapsed_s", r.elapsed_s},
                  {"simulations", r.simulations},
                  {"simulations_per_s", r.elapsed_s > 0 ? r.simulations / r.elapsed_s : 0.0},
                  {"interrupted", r.interrupted},
                  {"results", results}};
  // Per-flight records only when they were kept (quadtune-bench --runs).
  if (o.keep_runs) {
    ojson plants = ojson::array();
    for (const PlantSample& p : r.plants) plants.push_back(describe(p));
    report["plant_samples"] = plants;
    report["runs"] = runs;
  }
  return report;
}

}  // namespace quadtune
