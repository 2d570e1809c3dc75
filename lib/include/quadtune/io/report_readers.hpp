// Readers of the reports the tools write (the edges share the library's definitions):
// each report's schema is written in one io/*_report.cpp and read back here, into plain views,
// with every error naming the file and JSON path. quadtune-report draws from these views only;
// the unit tests round-trip each writer through its reader.
//
//   const SimReportView v = read_sim_report(read_ordered_json_file("run.json"), "run.json");
//   v.metrics.position_itae;
#pragma once

#include <array>
#include <complex>
#include <cstdint>
#include <istream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "quadtune/linear/state_space.hpp"

namespace quadtune {

// The headline metrics of one flight (a sim report's "metrics", or one flight of a tune
// report). Quadrotor runs have the position fields; single-state examples the tracking ones.
struct FlightMetricsView {
  bool quadrotor = true;
  double position_itae = 0.0, position_rms_m = 0.0, final_position_error_m = 0.0;
  double yaw_rms_rad = 0.0, max_tilt_deg = 0.0, saturation_fraction = 0.0;
  double tracking_rms = 0.0, final_tracking_error = 0.0;
};

struct FlightView {
  bool failed = false;
  double failure_time_s = 0.0;  // NaN when it flew to the end
  FlightMetricsView metrics;
};

struct SimReportView {
  std::string law, scenario;
  FlightView flight;
  struct Estimate {
    std::string name;
    double final_value = 0.0, true_value = 0.0;
  };
  std::vector<Estimate> estimates;
};

struct LoopMarginsView {
  std::string name, break_at;
  double gain_margin_db = 0.0, phase_crossover_rad_s = 0.0;
  double phase_margin_deg = 0.0, gain_crossover_rad_s = 0.0;
  double delay_margin_s = 0.0, disk_margin_alpha = 0.0;  // NaN where null (infinite or none)
};

struct MarginsView {
  bool stable = false;
  std::vector<LoopMarginsView> loops;
};

struct TuneReportView {
  std::string law, optimizer, termination_reason;
  std::vector<std::string> scenarios;
  double evaluations = 0.0, elapsed_s = 0.0, threads = 0.0;
  double initial_cost = 0.0, best_cost = 0.0;
  std::vector<std::pair<std::string, double>> initial_gains, best_gains;  // in report order
  std::vector<std::array<double, 3>> history;  // evaluation, cost, best so far
  // Per training scenario on the nominal plant, before and after.
  struct Flights {
    std::string scenario;
    FlightView initial, best;
  };
  std::vector<Flights> flights;
  struct Constraint {
    std::string name, sense;
    double bound = 0.0, value = 0.0;
    bool met = false;
  };
  std::vector<Constraint> constraints;
  std::optional<MarginsView> initial_margins, best_margins;  // null for laws without
  struct ValidationFlight {
    FlightView initial, best;
    bool regressed = false;
    std::string why;
  };
  struct Validation {
    std::string scenario;
    std::vector<ValidationFlight> plants;  // nominal first
  };
  std::vector<Validation> validation;
  bool regressed = false;
};

struct LinearizeReportView {
  std::string law;
  bool stable = false;
  std::vector<std::complex<double>> eigenvalues;
  std::vector<double> damping_ratios;
  struct Loop {
    LoopMarginsView margins;
    StateSpace loop_transfer;  // shapes checked: A n x n, B n x 1, C 1 x n, D 1 x 1
  };
  std::vector<Loop> loops;
};

struct ComparisonReportView {
  double simulations = 0.0, elapsed_s = 0.0, threads = 0.0;
  size_t plants = 0;
  struct Cell {
    std::string entry, scenario;
    double itae_mean = 0.0, itae_worst = 0.0, itae_p50 = 0.0, itae_p95 = 0.0, itae_p99 = 0.0;
    double position_rms_mean = 0.0, position_rms_p95 = 0.0, yaw_rms_mean = 0.0;
    double effort_mean = 0.0, failure_rate = 0.0;
  };
  std::vector<Cell> results;
};

// A trajectory CSV as quadtune-sim writes it (io/sim_report.hpp: a header row starting with t,
// then rows of numbers), by column.
struct TrajectoryCsvView {
  std::string file;
  std::vector<std::string> columns;
  std::vector<std::vector<double>> data;  // per column, all of one length
  const std::vector<double>* column(const std::string& name) const;  // nullptr if absent
};

SimReportView read_sim_report(const nlohmann::ordered_json& j, const std::string& file);
TuneReportView read_tune_report(const nlohmann::ordered_json& j, const std::string& file);
LinearizeReportView read_linearize_report(const nlohmann::ordered_json& j, const std::string& file);
ComparisonReportView read_comparison_report(const nlohmann::ordered_json& j,
                                            const std::string& file);
// A trajectory CSV is read as a stream: of a long one every k-th row is kept (and the last), k
// such that at most kMaxCsvRowsKept are, so its memory is bounded whatever its length; one of
// at most that many rows is kept whole. InputError names the file and line: no header, a bad
// number, a short or long row, a line beyond kMaxCsvLineBytes, a file beyond kMaxCsvBytes.
inline constexpr size_t kMaxCsvRowsKept = 200'000;
inline constexpr size_t kMaxCsvLineBytes = 1 << 16;
inline constexpr std::uintmax_t kMaxCsvBytes = std::uintmax_t{1} << 30;  // 1e6 rows: ~300 MB
TrajectoryCsvView read_trajectory_csv_file(const std::string& path);
// The same from text or a stream of `size_bytes` (which sets the rows kept).
TrajectoryCsvView read_trajectory_csv(const std::string& text, const std::string& file);
TrajectoryCsvView read_trajectory_csv(std::istream& in, const std::string& file,
                                      std::uintmax_t size_bytes);

}  // namespace quadtune
