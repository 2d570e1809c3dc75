// Batch comparison of controllers (issue 6): every entry (a controller with its gains: the
// thesis defaults or tuned ones) flies every scenario on every plant (the nominal one and
// robust samples, as in tuning), in parallel with OpenMP; results are kept in a fixed order, so
// they do not depend on the thread count.
//
//   ComparisonOptions o;
//   o.entries = {{"pid", ControllerKind::kPid, {}, "Table 3.3"}};
//   o.scenarios = {builtin_scenario("aerodrome").value()};
//   ComparisonResult r = run_comparison(o, {}, nullptr);
#pragma once

#include <atomic>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "quadtune/sim/mission.hpp"
#include "quadtune/tune/plant_sampling.hpp"

namespace quadtune {

struct ComparisonEntry {
  std::string label;  // e.g. "pid", "pid (tuned)"
  ControllerKind controller = ControllerKind::kPid;
  std::vector<std::pair<std::string, double>> gains;  // over the defaults
  std::string source;                                 // where the gains came from
};

struct ComparisonOptions {
  Mission base;  // vehicle, controller options, simulation
  std::vector<ComparisonEntry> entries;
  std::vector<Scenario> scenarios;  // quadrotor scenarios
  RobustOptions robust;             // samples = 0: nominal plant only
};

// One flight, reduced to the figures the comparison reports.
struct ComparisonRun {
  size_t entry = 0, scenario = 0, plant = 0;
  bool failed = false;
  double failure_time_s = -1.0;
  double itae = 0.0;            // position ITAE [m s²]
  double position_rms_m = 0.0;  // Euclidean position error RMS
  double yaw_rms_rad = 0.0;
  double effort_voltage = 0.0;  // ∫ Σ (Vi − Vh)² dt [V² s]
  double max_tilt_deg = 0.0;
  double saturation_fraction = 0.0;
  double final_position_error_m = 0.0;
};

struct Statistic {
  double mean = 0.0, worst = 0.0;
};

// One entry on one scenario over every plant. Failed runs count in failure_rate and are left
// out of the statistics (which are then over the runs that flew; NaN if none did).
struct ComparisonCell {
  size_t entry = 0, scenario = 0;
  int runs = 0, failures = 0;
  double failure_rate = 0.0;
  Statistic itae, position_rms_m, yaw_rms_rad, effort_voltage, max_tilt_deg, final_position_error_m;
  double saturation_fraction_mean = 0.0;
};

struct ComparisonResult {
  std::vector<PlantSample> plants;
  std::vector<ComparisonRun> runs;    // entry-major, then scenario, then plant
  std::vector<ComparisonCell> cells;  // entry-major, then scenario
  bool interrupted = false;
  double elapsed_s = 0.0;
};

// The batch in pieces, for distributing it (tools/common/mpi_batch.hpp): flight k (entry-major,
// then scenario, then plant) of comparison_flights() flights; fly_comparison flies the listed
// ones in parallel (OpenMP) into runs[k], done[k]; summarize_comparison turns every flown run
// into the cells, in the fixed order, whoever flew them.
size_t comparison_flights(const ComparisonOptions& o, size_t plants);
ComparisonRun fly_comparison_run(const ComparisonOptions& o, const std::vector<PlantSample>& plants,
                                 size_t k);
void fly_comparison(const ComparisonOptions& o, const std::vector<PlantSample>& plants,
                    const std::vector<size_t>& flights, std::vector<ComparisonRun>& runs,
                    std::vector<char>& done, const std::function<void(int, int)>& progress,
                    const std::atomic<bool>* interrupt);
ComparisonResult summarize_comparison(const ComparisonOptions& o, std::vector<PlantSample> plants,
                                      const std::vector<ComparisonRun>& runs,
                                      const std::vector<char>& done);

// `progress(done, total)` after each flight (from any thread, serialised); `interrupt` stops
// the batch early (the result then says interrupted and holds the flights finished).
ComparisonResult run_comparison(const ComparisonOptions& o,
                                const std::function<void(int, int)>& progress,
                                const std::atomic<bool>* interrupt);

}  // namespace quadtune
