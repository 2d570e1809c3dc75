#include "quadtune/io/sim_report.hpp"

#include "quadtune/control/registry.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>

namespace quadtune {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

nlohmann::ordered_json integrals(const ErrorIntegrals& e) {
  return {{"ise", e.ise}, {"iae", e.iae}, {"itae", e.itae}, {"rms", e.rms()}, {"max", e.max_abs}};
}

nlohmann::ordered_json optional_time(double t) {
  return t < 0.0 ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(t);
}

}  // namespace

nlohmann::ordered_json metrics_to_json(const QuadrotorMetrics& m) {
  nlohmann::ordered_json axes = nlohmann::ordered_json::object();
  const char* names[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a)
    if (m.axis_tracked[a]) axes[names[a]] = integrals(m.axis[a]);
  nlohmann::ordered_json steps = nlohmann::ordered_json::array();
  for (const StepMetrics& s : m.steps) {
    steps.push_back({{"axis", s.axis},
                     {"time_s", s.time_s},
                     {"from", s.from},
                     {"to", s.to},
                     {"overshoot_pct", s.overshoot_pct},
                     {"rise_time_s", optional_time(s.rise_time_s())},
                     {"settling_time_s", optional_time(s.settling_time_s())},
                     {"steady_state_error", s.steady_state_error}});
  }
  return {{"position", integrals(m.position)},
          {"axes", axes},
          {"yaw", integrals(m.yaw)},
          {"final_position_error_m", m.final_position_error_m},
          {"effort_voltage", m.inputs_are_voltages ? nlohmann::ordered_json(m.effort_voltage)
                                                   : nlohmann::ordered_json(nullptr)},
          {"effort_speed", m.effort_speed},
          {"saturation_fraction", m.saturation_fraction()},
          {"allocation_limited_fraction", m.allocation_limited_fraction()},
          {"max_tilt_deg", m.max_tilt_rad * kRadToDeg},
          {"duration_s", m.duration_s},
          {"steps", steps}};
}

nlohmann::ordered_json gains_to_json(const NamedGains& g) {
  nlohmann::ordered_json out = nlohmann::ordered_json::object();
  for (const GainSpec& s : g.specs()) out[s.name] = s.value;
  return out;
}

namespace {

nlohmann::ordered_json report_head(const Mission& mission, const RunStatus& status,
                                   const std::vector<Estimate>& estimates_in,
                                   nlohmann::ordered_json metrics) {
  nlohmann::ordered_json estimates = nlohmann::ordered_json::object();
  for (const Estimate& e : estimates_in)
    estimates[e.name] = {{"final", e.final_value}, {"true", e.true_value}};
  const SimulationOptions& o = mission.simulation;
  const RunStatus& run_status = status;
  nlohmann::ordered_json report = {
      {"schema", kSimSchema},
      {"controller", controller_name(mission.controller.kind)},
      {"law", law_name(mission.controller.kind, mission.scenario.kind)},
      {"scenario", mission.scenario.name},
      {"failed", run_status.failed},
      {"failure_time_s", run_status.failed ? nlohmann::ordered_json(run_status.failure_time_s)
                                           : nlohmann::ordered_json(nullptr)},
      {"failure_reason", failure_name(run_status.failure)},
      {"metrics", std::move(metrics)},
      {"gains", gains_to_json(mission_gains(mission))},
      {"simulation",
       {{"dt_s", o.dt_s},
        {"controller_period_steps", o.controller_period_steps},
        {"integrator", o.integrator == Integrator::kRk4 ? "rk4" : "dormand_prince"},
        {"duration_s", mission.scenario.duration_s},
        {"steps", run_status.steps}}}};
  if (!estimates_in.empty()) report["estimates"] = estimates;
  // What the law saw of the vehicle, when it saw anything but the true state at once.
  if (const SensingParams& s = mission.vehicle.sensing; s.any()) {
    nlohmann::ordered_json sensing;
    for (const SensingField& f : sensing_fields()) sensing[f.name] = s.*f.member;
    sensing["noise_seed"] = s.noise_seed;
    const double T = o.dt_s * o.controller_period_steps;
    sensing["motor_delay_periods"] = delay_periods(s, T);
    sensing["estimate_hold_periods"] = estimate_hold_periods(s, T);
    report["simulation"]["sensing"] = std::move(sensing);
  }
  return report;
}

}  // namespace

nlohmann::ordered_json sim_report(const Mission& mission, const QuadrotorRun& run) {
  return report_head(mission, run.status, run.estimates, metrics_to_json(run.metrics));
}

nlohmann::ordered_json sim_report(const Mission& mission, const TrackingRun& run) {
  const TrackingMetrics& m = run.metrics;
  return report_head(mission, run.status, run.estimates,
                     {{"tracking", integrals(m.error)},
                      {"final_tracking_error", m.final_error},
                      {"effort", m.effort},
                      {"control_total_variation", m.control_total_variation},
                      {"duration_s", m.duration_s}});
}

namespace {

std::string csv_header(const std::vector<std::string>& cols) {
  std::string out;
  for (size_t c = 0; c < cols.size(); ++c) out += (c ? "," : "") + cols[c];
  out += '\n';
  return out;
}

// Appends rows of `columns` values (row-major) as CSV lines.
void append_csv_rows(std::string& out, const double* data, size_t rows, size_t columns) {
  char buf[32];
  for (size_t r = 0; r < rows; ++r) {
    for (size_t c = 0; c < columns; ++c) {
      std::snprintf(buf, sizeof buf, "%s%.10g", c ? "," : "", data[r * columns + c]);
      out += buf;
    }
    out += '\n';
  }
}

}  // namespace

std::string trajectory_csv(const Trajectory& t) {
  std::string out = csv_header(t.columns());
  std::vector<double> row(t.columns().size());
  for (size_t r = 0; r < t.rows(); ++r) {
    for (size_t c = 0; c < row.size(); ++c) row[c] = t.at(r, c);
    append_csv_rows(out, row.data(), 1, row.size());
  }
  return out;
}

void CsvTrajectoryWriter::begin(const std::vector<std::string>& columns) {
  columns_ = columns.size();
  out_ << csv_header(columns);
}

void CsvTrajectoryWriter::write_rows(const double* data, std::size_t rows) {
  block_.clear();
  append_csv_rows(block_, data, rows, columns_);
  out_.write(block_.data(), static_cast<std::streamsize>(block_.size()));
}

nlohmann::ordered_json gain_listing(ControllerKind kind, ScenarioKind scenario,
                                    const VehicleParams& vehicle) {
  nlohmann::ordered_json out = {{"controller", controller_name(kind)},
                                {"law", law_name(kind, scenario)},
                                {"gains", nlohmann::ordered_json::object()}};
  const LawEntry& law = law_of(kind, scenario);
  NamedGains gains = law.default_gains();
  if (law.gains_for_vehicle) gains = law.gains_for_vehicle(std::move(gains), vehicle);
  for (const GainSpec& g : gains.specs())
    out["gains"][g.name] = {
        {"default", g.value}, {"lower", g.lower}, {"upper", g.upper}, {"unit", g.unit}};
  return out;
}

}  // namespace quadtune
