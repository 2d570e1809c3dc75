// The `tuning` object of a config (quadtune-tune), read strictly: unknown keys, wrong types,
// non-finite or out-of-range values throw InputError naming the file and JSON path.
//
//   "tuning": {
//     "optimizer": "nlopt:LN_BOBYQA", "max_evals": 400, "max_time_s": 0, "tolerance": 1e-4,
//     "seed": 0, "free": ["x.kp", "x.kd"], "bounds": {"x.kp": [0, 1]},
//     "weights": {"position_itae": 1, "yaw_itae": 1, "effort": 0.001, "saturation": 0.1,
//                 "max_tilt_deg": 0, "failure_penalty": 1000, ...},
//     "scenario_weights": {"aerodrome": 1, "helix": 0.5},
//     "robust": {"samples": 8, "mass": 0.2, "inertia": 0.2, "drag": 0.3, "lift": 0.1,
//                "rotor": 0.1, "weak_motor": 0, "aggregate": "mean"},
//     "constraints": ["max_tilt_deg<=30", "saturation_fraction<=0.05"],
//     "limits": "default",            // or "none": drop the default tilt and margin limits
//     "aggregate": "mean",            // over the scenarios: "mean" or "worst" (relative cost)
//     "normalize": "auto",            // scenario costs by their start value: auto | start | none
//     "validate": ["helix-climb", {"base": "helix", "duration_s": 30}],
//     "residual_interval_s": 0.05 }
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "quadtune/tune/gain_problem.hpp"
#include "quadtune/tune/optimizer.hpp"

namespace quadtune {

struct TuningSettings {
  GainTuningOptions problem;
  OptimizerOptions optimizer;
  bool optimizer_given = false;      // `optimizer` was set (else the tool picks one)
  bool default_limits = true;        // add default_limits() (tune/default_tuning.hpp)
  std::vector<Scenario> validation;  // scenarios flown, not tuned on
  bool validation_given = false;     // `validate` was set (an empty list: none)
};

// Applies the `tuning` object (at JSON path `path` of `file`) onto s.
void parse_tuning(const nlohmann::json& tuning, const std::string& file, const std::string& path,
                  TuningSettings* s);

// "name<=bound" or "name>=bound" (spaces allowed); false with the reason otherwise.
bool parse_constraint(const std::string& text, ConstraintSpec* out, std::string* why);
// "max_tilt_deg<=30"
std::string constraint_text(const ConstraintSpec& c);

}  // namespace quadtune
