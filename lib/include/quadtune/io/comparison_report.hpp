// The comparison report of quadtune-bench: schema quadtune.comparison/2.
//   {"schema", "entries": [{"label", "controller", "law", "gains_source", "gains"}],
//    "scenarios": [names], "plants": count per scenario, "robust": {...}, "threads", "seed",
//    "elapsed_s", "simulations", "simulations_per_s", "interrupted",
//    "results": [{"entry", "controller", "scenario", "runs", "failures", "failure_rate",
//                 "itae": {"mean", "worst", "p50", "p95", "p99"}, "position_rms_m": {...},
//                 "yaw_rms_rad": {...}, "effort_voltage": {...}, "max_tilt_deg": {...},
//                 "final_position_error_m": {...}, "saturation_fraction_mean"}],
//    and with --runs only (storage that grows with the samples):
//    "plant_samples": [descriptions],
//    "runs": [{"entry", "scenario", "plant", "failed", "failure_time_s", "itae",
//              "position_rms_m", "yaw_rms_rad", "effort_voltage", "max_tilt_deg",
//              "saturation_fraction", "final_position_error_m"}]}
// Statistics over no flown run are null. Version 2: "plants" became the count, the
// percentiles came in, the per-run records became optional.
#pragma once

#include <nlohmann/json.hpp>

#include "quadtune/tune/comparison.hpp"

namespace quadtune {

inline constexpr const char* kComparisonSchema = "quadtune.comparison/2";

nlohmann::ordered_json comparison_report(const ComparisonOptions& o, const ComparisonResult& r,
                                         int threads);

}  // namespace quadtune
