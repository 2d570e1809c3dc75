// Running integrals of a tracking error e(t), accumulated on the fly (SPEC §6):
//   ISE = ∫e² dt,  IAE = ∫|e| dt,  ITAE = ∫ t |e| dt,  RMS = sqrt(ISE / T),  max |e|.
// Integrals use the left rectangle rule on the simulation grid (error O(dt)).
#pragma once

#include <algorithm>
#include <cmath>

namespace quadtune {

struct ErrorIntegrals {
  double ise = 0.0;
  double iae = 0.0;
  double itae = 0.0;
  double max_abs = 0.0;
  double duration_s = 0.0;

  void add(double t, double e, double dt) {
    const double a = std::abs(e);
    ise += e * e * dt;
    iae += a * dt;
    itae += t * a * dt;
    max_abs = std::max(max_abs, a);
    duration_s += dt;
  }
  double rms() const { return duration_s > 0.0 ? std::sqrt(ise / duration_s) : 0.0; }
};

}  // namespace quadtune
