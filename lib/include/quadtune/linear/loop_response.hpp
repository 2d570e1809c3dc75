// Frequency-response data of a SISO loop for Bode and Nyquist plots (computed
// here, drawn by the report tool — python-control's *_response / *_plot split).
//
//   LoopResponse r = loop_response(L);       // 400 points, 1e-2 rad/s .. min(1e3, π/T)
//   // r.magnitude_db[i], r.phase_deg[i] (unwrapped) at r.frequency_rad_s[i]; r.real, r.imag
#pragma once

#include <vector>

#include "quadtune/linear/state_space.hpp"

namespace quadtune {

struct LoopResponse {
  std::vector<double> frequency_rad_s;  // log-spaced
  std::vector<double> magnitude_db;     // 20 log10 |L|
  // ∠L, unwrapped along the grid and shifted by whole turns to start in (−360°, 0], so that the
  // −180° crossings read as usual.
  std::vector<double> phase_deg;
  std::vector<double> real, imag;  // Nyquist: L(jω) (or L(e^{jωT}) for a sampled loop)
};

// L at `points` log-spaced frequencies from `lowest_rad_s` up to `highest_rad_s` (for a sampled
// loop at most 0.999 π/T, below the Nyquist frequency).
LoopResponse loop_response(const StateSpace& L, int points = 400, double lowest_rad_s = 1e-2,
                           double highest_rad_s = 1e3);

}  // namespace quadtune
