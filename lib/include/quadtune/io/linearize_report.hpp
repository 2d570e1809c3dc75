// The linearize report (DESIGN "linearize"): schema quadtune.linearize/1.
//   {"schema", "controller", "law", "gains", "hover": {"x", "y", "z", "psi"},
//    "trim": {"state": {name: value}, "rotor_speeds_rad_s": [4], "voltages": [4]},
//    "open_loop": {"A", "B", "state_names", "input_names"},            (16 states, V inputs)
//    "open_loop_ideal_rotors": {"A", "B", "state_names", "input_names"}, (12 states, ω inputs)
//    "closed_loop": {"state_names", "A", "sample_time_s" (0: continuous; > 0: A is the
//                    discrete one-step map), "eigenvalues": [[re, im], ...] (continuous
//                    equivalents), "damping_ratios",
//                    "natural_frequencies_rad_s", "stable", "equilibrium_residual"},
//    "loops": [{"name", "break_at", "gain_margin_db", "phase_crossover_rad_s",
//               "phase_margin_deg", "gain_crossover_rad_s", "delay_margin_s",
//               "disk_margin_alpha", "disk_gain_range", "disk_phase_deg", "closed_loop_stable",
//               "crossings": {"gain_margins_db", "phase_margins_deg", "delay_margins_s"}
//                 (each [[frequency_rad_s, value], ...]),
//               "loop_transfer": {"A", "B", "C", "D", "sample_time_s"}}],
// Every law is continuous-time by default (sample_time_s = 0); with quadtune-linearize --sampled
// the models are sampled-data (sample_time_s = controller period): L is L(z), at z = e^{jωT}.
//    "multiloop_disk_margin": {"break_at", "alpha_lower_bound", "gain_range", "phase_deg",
//                              "frequency_rad_s"}}
// Matrices are arrays of rows. An infinite margin is null with a "<key>_infinite": true
// companion; a frequency that does not exist is null.
#pragma once

#include <nlohmann/json.hpp>

#include "quadtune/linear/loop_analysis.hpp"
#include "quadtune/sim/mission.hpp"

namespace quadtune {

inline constexpr const char* kLinearizeSchema = "quadtune.linearize/1";

nlohmann::ordered_json matrix_to_json(const Eigen::MatrixXd& m);
// The margins of one broken loop, as in "loops" above (loop_transfer included if asked).
nlohmann::ordered_json loop_to_json(const BrokenLoop& b, bool with_transfer = true);
nlohmann::ordered_json linearize_report(const Mission& m, const NamedGains& gains,
                                        const HoverPoint& at, const LoopAnalysis& a);

}  // namespace quadtune
