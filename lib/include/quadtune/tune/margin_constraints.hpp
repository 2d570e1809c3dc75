// Stability margins as tuning constraints: "roll.phase_margin_deg>=45",
// "z.gain_margin_db>=6", "x.delay_margin_s>=0.05", "pitch.disk_margin_alpha>=0.5",
// "multiloop.disk_margin_alpha>=0.3", "max_real_eigenvalue<=-0.05" [1/s].
// Loops: z (U1), roll (U2), pitch (U3), yaw (U4), x (ux), y (uy), each broken with the others
// closed, about hover at the origin, for the cascade PID.
//
// Values are finite so that optimizers can use them: a gain margin is the distance in dB to the
// nearest destabilising gain, up or down (|GM| of the crossing nearest 0 dB; 100 dB when there
// is no phase crossover); a phase margin without gain crossover counts as 180°, a delay margin
// without one as 100 s. When the closed loop is not asymptotically stable every loop margin
// counts as at most 0: crossings of an unstable loop are no margin.
#pragma once

#include <string>
#include <vector>

#include "quadtune/linear/loop_analysis.hpp"

namespace quadtune {

struct MarginQuantity {
  enum class Kind { kLoop, kMultiloop, kStability };
  enum class Metric { kGainMarginDb, kPhaseMarginDeg, kDelayMarginS, kDiskMarginAlpha };
  Kind kind = Kind::kLoop;
  LoopPoint loop = LoopPoint::kU1;
  Metric metric = Metric::kPhaseMarginDeg;
};

// False (no reason) if `name` is not a margin quantity.
bool parse_margin_quantity(const std::string& name, MarginQuantity* out);
// The names a margin constraint may take, for error messages.
std::string margin_quantity_help();

// The quantity's value in an analysis (finite, as above).
double margin_value(const LoopAnalysis& a, const MarginQuantity& q);

}  // namespace quadtune
