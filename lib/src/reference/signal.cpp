#include "quadtune/reference/signal.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace quadtune {

Signal Signal::constant(double v) {
  Signal s;
  s.kind = Kind::kConstant;
  s.offset = v;
  return s;
}

Signal Signal::ramp(double slope, double offset) {
  Signal s;
  s.kind = Kind::kRamp;
  s.slope = slope;
  s.offset = offset;
  return s;
}

Signal Signal::sine(double amplitude, double frequency_rad_s, double phase_rad, double offset) {
  Signal s;
  s.kind = Kind::kSine;
  s.amplitude = amplitude;
  s.frequency_rad_s = frequency_rad_s;
  s.phase_rad = phase_rad;
  s.offset = offset;
  return s;
}

Signal Signal::piecewise(std::vector<double> times_s, std::vector<double> values) {
  Signal s;
  s.kind = Kind::kPiecewise;
  s.times_s = std::move(times_s);
  s.values = std::move(values);
  return s;
}

Signal Signal::pulse(double amplitude, double period_s, double width_fraction, double delay_s) {
  Signal s;
  s.kind = Kind::kPulse;
  s.amplitude = amplitude;
  s.period_s = period_s;
  s.width_fraction = width_fraction;
  s.delay_s = delay_s;
  return s;
}

std::vector<StepEvent> Signal::steps(double duration_s) const {
  std::vector<StepEvent> out;
  if (kind == Kind::kPiecewise) {
    for (size_t k = 0; k < times_s.size(); ++k)
      if (times_s[k] > 0.0 && times_s[k] < duration_s && values[k] != values[k + 1])
        out.push_back({times_s[k], values[k], values[k + 1]});
  } else if (kind == Kind::kPulse && period_s > 0.0) {
    // Edges by their period index (start + k·period accumulates no rounding, and a period
    // below the spacing of doubles near t cannot stall the loop).
    for (double k = 0.0; out.size() < kMaxReferenceSteps; k += 1.0) {
      const double start = delay_s + k * period_s;
      if (!(start < duration_s)) break;
      if (start > 0.0) out.push_back({start, 0.0, amplitude});
      const double fall = start + width_fraction * period_s;
      if (fall < duration_s && out.size() < kMaxReferenceSteps)
        out.push_back({fall, amplitude, 0.0});
    }
  }
  if (out.size() > kMaxReferenceSteps) out.resize(kMaxReferenceSteps);
  return out;
}

double Signal::step_count(double duration_s) const {
  if (kind == Kind::kPiecewise) {
    double n = 0.0;
    for (size_t k = 0; k < times_s.size(); ++k)
      if (times_s[k] > 0.0 && times_s[k] < duration_s && values[k] != values[k + 1]) n += 1.0;
    return n;
  }
  if (kind != Kind::kPulse || !(period_s > 0.0) || !(duration_s > delay_s)) return 0.0;
  const double periods = std::ceil((duration_s - delay_s) / period_s);
  return std::isfinite(periods) ? 2.0 * periods : 1e300;
}

}  // namespace quadtune
