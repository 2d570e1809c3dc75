#include "quadtune/linear/loop_response.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>

namespace quadtune {

LoopResponse loop_response(const StateSpace& L, int points, double lowest_rad_s,
                           double highest_rad_s) {
  constexpr double kDeg = 180.0 / std::numbers::pi;
  const double top = L.sample_time_s > 0.0
                         ? std::min(highest_rad_s, 0.999 * std::numbers::pi / L.sample_time_s)
                         : highest_rad_s;
  const FrequencyResponse f(L);
  LoopResponse r;
  double unwrap = 0.0, previous = 0.0;
  for (int i = 0; i < points; ++i) {
    const double w =
        lowest_rad_s * std::pow(top / lowest_rad_s, static_cast<double>(i) / (points - 1));
    const std::complex<double> g = f.siso(w);
    double phase = std::arg(g) * kDeg;
    if (i > 0) {
      while (phase + unwrap - previous > 180.0) unwrap -= 360.0;
      while (phase + unwrap - previous < -180.0) unwrap += 360.0;
    }
    previous = phase + unwrap;
    r.frequency_rad_s.push_back(w);
    r.magnitude_db.push_back(20.0 * std::log10(std::abs(g)));
    r.phase_deg.push_back(previous);
    r.real.push_back(g.real());
    r.imag.push_back(g.imag());
  }
  const double turns = std::ceil(r.phase_deg.front() / 360.0);
  for (double& p : r.phase_deg) p -= 360.0 * turns;
  return r;
}

}  // namespace quadtune
