// Batch comparison of controllers: every entry (a controller with its gains: the
// thesis defaults or tuned ones) flies every scenario on every plant (the nominal one and
// robust samples, as in tuning), in parallel with OpenMP, optionally over MPI ranks.
// The plants stream in blocks of kComparisonBlock: a block's flights are flown, then folded into
// the cells in a fixed order (entry, scenario, plant), so memory does not grow with the sample
// count and the results do not depend on the thread or rank count.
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
  // Keep every flight and plant in the result (ComparisonResult::runs, ::plants): storage that
  // grows with the sample count, off unless asked for (quadtune-bench --runs).
  bool keep_runs = false;
};

inline constexpr size_t kComparisonBlock = 256;  // plants per block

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

// Over the runs that flew: exact mean (summed in plant order) and worst; nearest-rank
// percentiles within QuantileSketch::kRelativeAccuracy (0.5 %) of the exact ones.
struct Statistic {
  double mean = 0.0, worst = 0.0, p50 = 0.0, p95 = 0.0, p99 = 0.0;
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
  size_t plant_count = 0;             // plants per scenario (nominal + samples)
  size_t simulations = 0;             // flights flown
  std::vector<PlantSample> plants;    // with keep_runs only
  std::vector<ComparisonRun> runs;    // with keep_runs only: block by block, entry-major inside
  std::vector<ComparisonCell> cells;  // entry-major, then scenario
  bool interrupted = false;
  double elapsed_s = 0.0;
};

// The processes a batch is spread over: one by default. tools/common/mpi_batch.hpp gives MPI
// ranks: each flies the flight groups g ≡ rank (mod size) of every block (a group: up to
// kEnsembleGroup plants of one entry and scenario, flown as one or more ensembles), and `exchange`
// brings every process's flown runs of the block to rank 0 (runs[i], done[i]) and returns whether
// any process was interrupted, so that all of them stop after the same block. Only rank 0's result
// is whole.
struct BatchProcesses {
  int rank = 0, size = 1;
  std::function<bool(std::vector<ComparisonRun>& runs, std::vector<char>& done, bool interrupted)>
      exchange;
};

// `progress(done, total)` after each of this process's flights (from any thread, serialised);
// `interrupt` stops the batch early (the result then says interrupted and holds the flights
// finished).
ComparisonResult run_comparison(const ComparisonOptions& o,
                                const std::function<void(int, int)>& progress,
                                const std::atomic<bool>* interrupt,
                                const BatchProcesses& processes = {});

}  // namespace quadtune
