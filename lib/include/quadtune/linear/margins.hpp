// Stability margins of a negative-feedback loop 1/(1 + L) from L(s) (SPEC §6), as MATLAB's
// allmargin and python-control's stability_margins define them:
//   gain margin  GM = 1/|L(jω_pc)| at each phase crossover ω_pc (L(jω_pc) real and negative),
//                reported in dB; the worst is the one nearest 0 dB (negative: the loop goes
//                unstable if its gain is *reduced* by that much);
//   phase margin PM = 180° + ∠L(jω_gc) at each gain crossover (|L(jω_gc)| = 1), in (−180, 180];
//                the worst is the smallest;
//   delay margin (PM mod 360°) / ω_gc in seconds at each gain crossover; the worst is the
//                smallest;
//   symmetric disk margin α = 1 / max_ω |S − 1/2|, S = 1/(1 + L) (Seiler, Packard & Gahinet,
//                "An introduction to disk margins", IEEE Control Systems 2020): the loop stays
//                stable for any simultaneous gain in [(2 − α)/(2 + α), (2 + α)/(2 − α)] and
//                phase within ±2 atan(α/2).
// Frequencies come from a log grid, refined by regula falsi to 1e-12 relative; a quantity that does
// not exist (no crossover) is +∞ (its frequency NaN).
#pragma once

#include <limits>
#include <vector>

#include "quadtune/linear/state_space.hpp"

namespace quadtune {

struct MarginOptions {
  double min_frequency_rad_s = 1e-4;
  double max_frequency_rad_s = 1e4;
  int points_per_decade = 15;  // crossings closer than a factor 10^(1/15) = 1.17 may be missed
  // The disk margin and the stability of the loop closed alone, which it needs (a report's);
  // without them LoopMargins keeps its defaults there (a tuner whose limits read neither).
  bool disk_margin = true;
};

struct Crossing {
  double frequency_rad_s = 0.0;
  double value = 0.0;  // GM [dB] or PM [deg] or delay margin [s]
};

struct DiskMargin {
  double alpha = 0.0;  // 0 when the closed loop is unstable
  double frequency_rad_s = std::numeric_limits<double>::quiet_NaN();  // where |S − 1/2| peaks
  double gain_lower = 1.0, gain_upper = 1.0;  // guaranteed gain variation (factors)
  double phase_deg = 0.0;                     // guaranteed phase variation ±
};

// The gain and phase variations a symmetric disk margin α guarantees.
DiskMargin disk_margin_from_alpha(double alpha, double frequency_rad_s);

struct LoopMargins {
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<Crossing> gain_margins;   // every phase crossover
  std::vector<Crossing> phase_margins;  // every gain crossover
  std::vector<Crossing> delay_margins;  // every gain crossover
  double gain_margin_db = kInf, phase_crossover_rad_s = std::numeric_limits<double>::quiet_NaN();
  double phase_margin_deg = kInf, gain_crossover_rad_s = std::numeric_limits<double>::quiet_NaN();
  double delay_margin_s = kInf;
  DiskMargin disk;
  bool closed_loop_stable = true;  // of 1/(1 + L): every eigenvalue of A − B(1+D)⁻¹C in Re < 0
                                   // (with MarginOptions::disk_margin only)
};

// Margins of the SISO loop L (B n x 1, C 1 x n, D 1 x 1).
LoopMargins loop_margins(const StateSpace& L, const MarginOptions& o = {});

// Multi-loop symmetric disk margin for simultaneous, independent perturbations of every channel
// of the square loop L (m x m): α ≥ 1 / max_ω σ̄(D (S − I/2) D⁻¹) with S = (I + L)⁻¹ and D a
// diagonal scaling (Osborne balancing) at each frequency — the D-scaled upper bound of μ, so the
// α returned is a guaranteed (conservative) lower bound on the true multi-loop disk margin.
DiskMargin multiloop_disk_margin(const StateSpace& L, const MarginOptions& o = {});

// Stability of the negative-feedback closed loop of L.
bool feedback_is_stable(const StateSpace& L);

}  // namespace quadtune
