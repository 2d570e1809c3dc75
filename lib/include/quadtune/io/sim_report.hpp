// The sim report (DESIGN "sim"): schema quadtune.sim/1.
//   {"schema", "controller", "scenario", "failed", "failure_time_s", "failure_reason",
//    "metrics": {"position": {"ise","iae","itae","rms","max"}, "axes": {"x": {...}, ...},
//                "yaw": {...}, "final_position_error_m", "effort_voltage", "effort_speed",
//                "saturation_fraction", "allocation_limited_fraction", "max_tilt_deg",
//                "steps": [{"axis","time_s","from","to","overshoot_pct","rise_time_s",
//                           "settling_time_s","steady_state_error"}]},
//    "estimates": {name: {"final", "true"}}, "gains": {...}, "simulation": {...}}
// Quantities that do not exist (a rise time never reached) are null.
#pragma once

#include <nlohmann/json.hpp>
#include <ostream>
#include <string>

#include "quadtune/metrics/quadrotor_metrics.hpp"
#include "quadtune/sim/mission.hpp"
#include "quadtune/sim/trajectory.hpp"

namespace quadtune {

inline constexpr const char* kSimSchema = "quadtune.sim/1";

nlohmann::ordered_json metrics_to_json(const QuadrotorMetrics& m);
nlohmann::ordered_json gains_to_json(const NamedGains& g);
nlohmann::ordered_json sim_report(const Mission& mission, const QuadrotorRun& run);
// For the single-state examples: metrics {tracking {ise, iae, itae, rms, max},
// final_tracking_error, effort, control_total_variation, duration_s}.
nlohmann::ordered_json sim_report(const Mission& mission, const TrackingRun& run);

// The named gains of the law `kind` flies on `scenario` scenarios (quadtune-sim --list-gains),
// its defaults and bounds carried to `vehicle`:
// {"controller", "law", "gains": {name: {"default", "lower", "upper", "unit"}}}.
nlohmann::ordered_json gain_listing(ControllerKind kind, ScenarioKind scenario,
                                    const VehicleParams& vehicle = thesis_vehicle());

// CSV with a header row; numbers with 10 significant digits.
std::string trajectory_csv(const Trajectory& t);

// The same CSV written as the rows are flown (SimulationOptions::trajectory_sink), so a long
// log never waits whole in memory. Errors surface when the stream is closed.
class CsvTrajectoryWriter final : public TrajectorySink {
 public:
  explicit CsvTrajectoryWriter(std::ostream& out) : out_(out) {}
  void begin(const std::vector<std::string>& columns) override;
  void write_rows(const double* data, std::size_t rows) override;

 private:
  std::ostream& out_;
  std::size_t columns_ = 0;
  std::string block_;  // one block's text, reused
};

}  // namespace quadtune
