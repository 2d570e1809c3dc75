// What stands between the vehicle's true state and the law, as a flight controller sees it:
// sensor noise, estimate lag and update rate, gyro and D-term low-pass filters, and the delay
// between the controller's output and the motors. Every part is off (0) by default, so the
// thesis vehicle's law sees the true state at once, as the thesis assumes.
//
// The chain, every controller tick (period T):
//   p, q, r    → + bias (random walk) + white noise → gyro low-pass → D-term low-pass → law
//   x, v, η    → first-order estimate lag → (x, v only) held at the estimate rate → + noise → law
//   rotor ω    → law (the rotor-speed loop's own measurement, not filtered)
//   law output → delayed by whole controller periods → plant
// The thesis laws read rates only in their derivative terms (PID) and their rate errors
// (backstepping), so both filters act in series on every rate they read. Filters are first
// order, discretized exactly at the tick: s ← s + (1 − e^{−ωT}) (in − s).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <span>
#include <string>

namespace quadtune {

struct SensingParams {
  double gyro_noise_density = 0.0;  // [rad/s/√Hz] white noise on p, q, r
  double gyro_bias_walk = 0.0;      // [rad/s/√s] random walk of the gyro bias
  double attitude_noise_rad = 0.0;  // [rad] σ of the attitude estimate, per tick
  double position_noise_m = 0.0;    // [m] σ of the position estimate, per estimate sample
  double velocity_noise_m_s = 0.0;  // [m/s] σ of the velocity estimate, per estimate sample
  double estimate_lag_s = 0.0;      // [s] first-order lag of position, velocity, attitude
  double estimate_rate_hz = 0.0;    // [Hz] position and velocity updates; 0: every tick
  double gyro_cutoff_hz = 0.0;      // [Hz] first-order gyro low-pass; 0: none
  double dterm_cutoff_hz = 0.0;     // [Hz] first-order D-term low-pass; 0: none
  double motor_delay_s = 0.0;       // [s] controller output to the motors
  std::uint64_t noise_seed = 1;     // with a flight's stream, names its noise

  bool noisy() const {
    return gyro_noise_density > 0.0 || gyro_bias_walk > 0.0 || attitude_noise_rad > 0.0 ||
           position_noise_m > 0.0 || velocity_noise_m_s > 0.0;
  }
  // Whether the law sees anything but the true state, at once.
  bool any() const {
    return noisy() || estimate_lag_s > 0.0 || estimate_rate_hz > 0.0 || gyro_cutoff_hz > 0.0 ||
           dterm_cutoff_hz > 0.0 || motor_delay_s > 0.0;
  }
};

// Bounds on what a user may ask for.
inline constexpr double kMaxSensingDelayS = 1.0;  // estimate lag, motor delay [s]
inline constexpr int kMaxDelayPeriods = 1000;     // motor delay in controller periods
inline constexpr double kMaxNoise = 1e3;          // any noise figure, in its unit

// The named fields of SensingParams as spelt in JSON (a vehicle's "sensing" object), each with
// its largest legal value; noise_seed is an integer of its own.
struct SensingField {
  const char* name;
  double SensingParams::*member;
  double max;
};
std::span<const SensingField> sensing_fields();
// Why `s` is not legal whatever the controller's period ("sensing.<field>: ..."; empty: it is).
std::string sensing_invalid(const SensingParams& s);

// Why `s` cannot be flown with a controller period T (empty: it can): cutoffs and the estimate
// rate below the controller's Nyquist frequency 1/(2T), the delay within kMaxDelayPeriods.
std::string sensing_problem(const SensingParams& s, double controller_period_s);

// Whole controller periods of the motor delay (rounded to the nearest), and of one estimate
// sample (at least 1).
inline int delay_periods(const SensingParams& s, double T) {
  return static_cast<int>(std::lround(s.motor_delay_s / T));
}
inline int estimate_hold_periods(const SensingParams& s, double T) {
  if (s.estimate_rate_hz <= 0.0) return 1;
  return std::max(1, static_cast<int>(std::lround(1.0 / (s.estimate_rate_hz * T))));
}
// What both linear models take the estimate hold as: its mean lag (N − 1) T / 2 [s] against an
// estimate at every tick, for a hold of N ticks (0: no hold).
inline double estimate_hold_lag_s(const SensingParams& s, double T) {
  return (estimate_hold_periods(s, T) - 1) * T / 2.0;
}

// Two independent standard normal numbers that depend only on (key, counter): the same for a
// flight in any lane, thread or rank. SplitMix64's finalizer hashes the counter into two 32-bit
// uniforms, Box–Muller turns them into normals (|z| < 6.7 by the uniforms' resolution).
inline std::uint64_t mix64(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}
struct NormalPair {
  double first, second;
};
inline NormalPair counter_normals(std::uint64_t key, std::uint64_t counter) {
  const std::uint64_t h = mix64(key ^ mix64(counter));
  const double u1 = (static_cast<double>(h >> 32) + 0.5) * 0x1p-32;    // (0, 1)
  const double u2 = static_cast<double>(h & 0xFFFFFFFFull) * 0x1p-32;  // [0, 1)
  const double r = std::sqrt(-2.0 * std::log(u1)), a = 2.0 * std::numbers::pi * u2;
  return {r * std::cos(a), r * std::sin(a)};
}
// The key of flight `stream` under `seed`.
inline std::uint64_t noise_key(std::uint64_t seed, std::uint64_t stream) {
  return mix64(mix64(seed) ^ (stream * 0xD1B54A32D192ED03ull));
}

}  // namespace quadtune
