// Reference signals with analytic first and second derivatives (SPEC §5).
//
//   Signal::constant(5.0)
//   Signal::ramp(1.0)                          // zd = t
//   Signal::sine(1.0, 0.25, 30.0)              // sin(0.25 t + 30)
//   Signal::piecewise({5, 20}, {0, 5, -7})      // 0 on [0,5), 5 on [5,20), -7 after
//   Signal::pulse(M_PI / 8, 25.0, 0.5)          // Simulink Pulse Generator, high at t = 0
//
// Steps and pulses are discontinuous: their derivatives are zero between edges. A controller
// that needs smooth derivatives passes them through a ReferencePrefilter (prefilter.hpp).
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

namespace quadtune {

// Value [unit], first [unit/s] and second [unit/s^2] time derivative of a reference, for any
// scalar (a set-point computed from the state carries the state's derivatives).
template <typename T>
struct SignalSampleT {
  T value = T(0.0);
  T rate = T(0.0);
  T accel = T(0.0);
};
using SignalSample = SignalSampleT<double>;

// A reference sample (double) as a sample of scalar T.
template <typename T>
SignalSampleT<T> sample_as(const SignalSample& s) {
  return {T(s.value), T(s.rate), T(s.accel)};
}

// The most steps (jumps) one reference may have within a mission: each is measured (SPEC §6
// step metrics), so their number bounds a mission's memory. Configs with more are refused.
inline constexpr std::size_t kMaxReferenceSteps = 10000;

// A step of a reference: at time_s the value jumps from `from` to `to`.
struct StepEvent {
  double time_s = 0.0;
  double from = 0.0;
  double to = 0.0;
};

struct Signal {
  enum class Kind { kConstant, kRamp, kSine, kPiecewise, kPulse };
  Kind kind = Kind::kConstant;
  // constant: offset; ramp: offset + slope t; sine: offset + amplitude sin(frequency t + phase)
  double offset = 0.0;
  double slope = 0.0;            // [unit/s]
  double amplitude = 0.0;        // sine, pulse
  double frequency_rad_s = 0.0;  // sine
  double phase_rad = 0.0;        // sine
  double period_s = 0.0;         // pulse
  double width_fraction = 0.5;   // pulse: fraction of the period spent high
  double delay_s = 0.0;          // pulse: phase delay (low before it)
  std::vector<double> times_s;   // piecewise: switching times, increasing
  std::vector<double> values;    // piecewise: values.size() == times_s.size() + 1

  static Signal constant(double v);
  static Signal ramp(double slope, double offset = 0.0);
  static Signal sine(double amplitude, double frequency_rad_s, double phase_rad = 0.0,
                     double offset = 0.0);
  static Signal piecewise(std::vector<double> times_s, std::vector<double> values);
  static Signal pulse(double amplitude, double period_s, double width_fraction = 0.5,
                      double delay_s = 0.0);

  SignalSample at(double t) const;
  // The value alone (cheaper for a sine: no cosine).
  double value(double t) const;
  // True for signals with jumps (piecewise, pulse): derivatives need a pre-filter.
  bool has_steps() const { return kind == Kind::kPiecewise || kind == Kind::kPulse; }
  // The jumps of a piecewise or pulse signal up to duration_s (t > 0 only), at most
  // kMaxReferenceSteps of them (the first in time).
  std::vector<StepEvent> steps(double duration_s) const;
  // How many jumps steps(duration_s) would list without the cap, found without listing them
  // (a pulse's count from its period); saturates at a large value instead of overflowing.
  double step_count(double duration_s) const;
  // Piecewise: the number of switching times <= t, so values[piecewise_index(t)] is the value
  // at t (values hold on left-closed intervals [t_k, t_k+1)); 0 for a NaN t.
  size_t piecewise_index(double t) const;

 private:
  double piecewise_value(double t) const;
  double pulse_value(double t) const;
};

// Inline: a mission samples its references every step (sample_references, scenario.hpp).
inline SignalSample Signal::at(double t) const {
  switch (kind) {
    case Kind::kConstant:
      return {offset, 0.0, 0.0};
    case Kind::kRamp:
      return {offset + slope * t, slope, 0.0};
    case Kind::kSine: {
      const double w = frequency_rad_s, arg = w * t + phase_rad;
      return {offset + amplitude * std::sin(arg), amplitude * w * std::cos(arg),
              -amplitude * w * w * std::sin(arg)};
    }
    case Kind::kPiecewise:
      return {piecewise_value(t), 0.0, 0.0};
    case Kind::kPulse:
      return {pulse_value(t), 0.0, 0.0};
  }
  return {};
}

// The same values as at(t).value, without the derivatives' sample (the residuals of a
// least-squares tuning read them).
inline double Signal::value(double t) const {
  switch (kind) {
    case Kind::kConstant:
      return offset;
    case Kind::kRamp:
      return offset + slope * t;
    case Kind::kSine:
      return offset + amplitude * std::sin(frequency_rad_s * t + phase_rad);
    case Kind::kPiecewise:
      return piecewise_value(t);
    case Kind::kPulse:
      return pulse_value(t);
  }
  return 0.0;
}

inline size_t Signal::piecewise_index(double t) const {
  // A linear scan: scenarios have a handful of steps.
  size_t k = 0;
  while (k < times_s.size() && times_s[k] <= t) ++k;
  return k;
}

inline double Signal::piecewise_value(double t) const {
  return values[piecewise_index(t)];
}

inline double Signal::pulse_value(double t) const {
  if (t < delay_s) return 0.0;
  const double since = t - delay_s;
  const double phase = since - period_s * std::floor(since / period_s);
  return phase < width_fraction * period_s ? amplitude : 0.0;
}

}  // namespace quadtune
