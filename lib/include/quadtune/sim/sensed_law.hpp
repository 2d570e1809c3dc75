// A law flown through the vehicle's sensing and actuation (model/sensing.hpp): what the closed
// loop ticks instead of the law itself. With nothing to sense (the thesis vehicle) every call
// goes straight to the law with the true state, so results are the law's own bit for bit.
//
// Three forms, one chain:
// - flight: noise, filters, the estimate hold and the motor delay, tick by tick;
// - the sampled-data model (linear_model()): the same without noise, and the estimate hold
//   (which makes the loop periodic, not time-invariant at the tick) replaced by its mean lag, a
//   first-order lag of (N − 1) T / 2 for a hold of N ticks; the motor delay stays exact, its
//   buffer among the loop states;
// - the continuous-time model (linear/closed_loop_model.cpp builds it): the filters and lags as
//   first-order states, the hold as the same mean lag, the motor delay as its second-order Padé
//   approximant per input,
//     e^{−sτ} ≈ (1 − sτ/2 + s²τ²/12) / (1 + sτ/2 + s²τ²/12).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <span>
#include <type_traits>
#include <vector>

#include "quadtune/model/kinematics.hpp"
#include "quadtune/model/sensing.hpp"
#include "quadtune/model/state.hpp"
#include "quadtune/reference/scenario.hpp"
#include "quadtune/scalar.hpp"
#include "quadtune/simd/lanes.hpp"

namespace quadtune {

// The estimate channels: x y z vx vy vz (held at the estimate rate), φ θ ψ.
inline constexpr int kEstimateChannels = 9;
inline constexpr int kHeldChannels = 6;
inline constexpr int kRateChannels = 3;  // p q r

// The sensing a law's chain applies: without the D-term low-pass for a law that filters its D
// term itself (Law::kOwnsDtermFilter: it differentiates the gyro-filtered rate through it).
template <typename Law>
SensingParams chain_sensing(SensingParams s) {
  if constexpr (requires { Law::kOwnsDtermFilter; })
    if (Law::kOwnsDtermFilter) s.dterm_cutoff_hz = 0.0;
  return s;
}

// LawHeld is the law's type (the wrapper owns a copy: the sampled-data model copies it) or a
// reference to it (a flight: the law stays the caller's).
template <typename LawHeld, typename T>
class SensedLaw {
 public:
  using Law = std::remove_reference_t<LawHeld>;
  // `streams`: each lane's noise stream (one for a scalar flight); T the controller period [s].
  SensedLaw(const LawHeld& law, const SensingParams& s, double period_s,
            std::span<const std::uint64_t> streams)
      : law_(law), s_(chain_sensing<Law>(s)), active_(s.any()), T_(period_s) {
    if (!active_) return;
    const auto alpha = [&](double cutoff_hz) {
      return cutoff_hz > 0.0 ? 1.0 - std::exp(-2.0 * std::numbers::pi * cutoff_hz * T_) : 1.0;
    };
    a_gyro_ = alpha(s_.gyro_cutoff_hz);
    a_dterm_ = alpha(s_.dterm_cutoff_hz);
    a_lag_ = s.estimate_lag_s > 0.0 ? 1.0 - std::exp(-T_ / s.estimate_lag_s) : 1.0;
    hold_ = estimate_hold_periods(s, T_);
    delay_ = delay_periods(s, T_);
    ring_.assign(static_cast<std::size_t>(delay_), QuadInput<T>::Zero());
    const double hz = 1.0 / T_;
    white_gyro_ = s.gyro_noise_density * std::sqrt(hz);  // σ per sample of a density
    walk_gyro_ = s.gyro_bias_walk * std::sqrt(T_);
    for (int i = 0; i < kLanes; ++i)
      keys_[i] = noise_key(s.noise_seed, streams[std::min<std::size_t>(i, streams.size() - 1)]);
  }

  // For the sampled-data model: no noise, the hold as its mean lag (see above).
  void linear_model() {
    linear_ = true;
    if (const double lag = estimate_hold_lag_s(s_, T_); lag > 0.0)
      a_hold_ = 1.0 - std::exp(-T_ / lag);
    hold_ = 1;
  }

  void reset(double t0, const QuadState<T>& x0) {
    law_.reset(t0, x0);
    if (!active_) return;
    for (int j = 0; j < kRateChannels; ++j) gyro_[j] = dterm_[j] = x0[idx::p + j];
    for (int j = 0; j < kRateChannels; ++j) bias_[j] = T(0.0);
    for (int j = 0; j < kEstimateChannels; ++j) lag_[j] = x0[j];
    for (int j = 0; j < kHeldChannels; ++j) held_[j] = hold_lag_[j] = x0[j];
    tick_ = 0;
    filled_ = false;
    next_ = 0;
  }

  QuadInput<T> update(double t, const QuadState<T>& x, double dt) {
    if (!active_) return law_.update(t, x, dt);
    measure(x);
    return delayed(law_.update(t, seen_, dt));
  }
  QuadInput<T> update(double t, const QuadState<T>& x, double dt, const EulerTrig<T>& trig,
                      const QuadReferenceSample& r) {
    if (!active_) return law_.update(t, x, dt, trig, r);
    measure(x);
    const EulerTrig<T> seen_trig(seen_[idx::phi], seen_[idx::theta]);
    return delayed(law_.update(t, seen_, dt, seen_trig, r));
  }

  MaskOf<T> allocation_limited() const { return law_.allocation_limited(); }
  Law& law() { return law_; }
  const SensingParams& params() const { return s_; }
  int delay_ticks() const { return delay_; }

  // The sampled-data model's loop states: the law's, then the chain's (filters, lags, the
  // motor delay's buffer, oldest first).
  std::vector<T> loop_state() const {
    std::vector<T> v = law_.loop_state();
    if (!active_) return v;
    for (int j = 0; j < kRateChannels; ++j) v.push_back(gyro_[j]);
    for (int j = 0; j < kRateChannels; ++j) v.push_back(dterm_[j]);
    for (int j = 0; j < kEstimateChannels; ++j) v.push_back(lag_[j]);
    for (int j = 0; j < kHeldChannels; ++j) v.push_back(hold_lag_[j]);
    for (int k = 0; k < delay_; ++k)
      for (int i = 0; i < kInputSize; ++i) v.push_back(ring_[(next_ + k) % delay_][i]);
    return v;
  }
  void set_loop_state(const std::vector<T>& v) {
    const std::size_t own = v.size() - chain_states();
    law_.set_loop_state(std::vector<T>(v.begin(), v.begin() + static_cast<long>(own)));
    if (!active_) return;
    std::size_t c = own;
    for (int j = 0; j < kRateChannels; ++j) gyro_[j] = v[c++];
    for (int j = 0; j < kRateChannels; ++j) dterm_[j] = v[c++];
    for (int j = 0; j < kEstimateChannels; ++j) lag_[j] = v[c++];
    for (int j = 0; j < kHeldChannels; ++j) hold_lag_[j] = v[c++];
    next_ = 0;
    for (int k = 0; k < delay_; ++k)
      for (int i = 0; i < kInputSize; ++i) ring_[k][i] = v[c++];
    filled_ = true;
  }
  void break_loop(auto p, const T& d) { law_.break_loop(p, d); }
  const T& loop_signal(auto p) const { return law_.loop_signal(p); }

 private:
  static constexpr int kLanes = kIsEnsemble<T> ? kLaneWidth : 1;

  std::size_t chain_states() const {
    if (!active_) return 0;
    return 2 * kRateChannels + kEstimateChannels + kHeldChannels +
           static_cast<std::size_t>(delay_) * kInputSize;
  }

  // Two standard normal numbers per lane for pair `pair` of this tick.
  std::array<T, 2> normals(int pair) const {
    const std::uint64_t counter = tick_ * 8u + static_cast<std::uint64_t>(pair);
    if constexpr (kIsEnsemble<T>) {
      std::array<T, 2> n{T(0.0), T(0.0)};
      for (int i = 0; i < kLaneWidth; ++i) {
        const NormalPair z = counter_normals(keys_[i], counter);
        n[0].set(i, z.first);
        n[1].set(i, z.second);
      }
      return n;
    } else {
      const NormalPair z = counter_normals(keys_[0], counter);
      return {T(z.first), T(z.second)};
    }
  }

  // The pairs of a tick: 0–2 the gyro's white noise (p, q, r) and bias steps (p, q, r), 3–5
  // the held estimates' (x … vz, at a sample), 6–7 the attitude's (φ, θ, ψ).
  void measure(const QuadState<T>& x) {
    const bool noise = !linear_ && s_.noisy();
    seen_ = x;
    std::array<T, 6> gyro_noise{};
    if (noise)
      for (int k = 0; k < 3; ++k) {
        const std::array<T, 2> z = normals(k);
        gyro_noise[2 * k] = z[0];
        gyro_noise[2 * k + 1] = z[1];
      }
    for (int j = 0; j < kRateChannels; ++j) {
      T g = x[idx::p + j];
      if (noise) {
        bias_[j] += walk_gyro_ * gyro_noise[3 + j];
        g += bias_[j] + white_gyro_ * gyro_noise[j];
      }
      gyro_[j] += a_gyro_ * (g - gyro_[j]);
      dterm_[j] += a_dterm_ * (gyro_[j] - dterm_[j]);
      seen_[idx::p + j] = dterm_[j];
    }
    const bool sample = tick_ % static_cast<std::uint64_t>(hold_) == 0;
    const bool attitude_noise = noise && s_.attitude_noise_rad > 0.0;
    std::array<T, 2> held_noise{}, attitude{};
    for (int j = 0; j < kEstimateChannels; ++j) {
      lag_[j] += a_lag_ * (x[j] - lag_[j]);
      if (j >= kHeldChannels) {
        seen_[j] = lag_[j];
        if (attitude_noise) {
          if ((j - kHeldChannels) % 2 == 0) attitude = normals(6 + (j - kHeldChannels) / 2);
          seen_[j] += s_.attitude_noise_rad * attitude[(j - kHeldChannels) % 2];
        }
        continue;
      }
      hold_lag_[j] += a_hold_ * (lag_[j] - hold_lag_[j]);
      if (sample) {
        held_[j] = hold_lag_[j];
        const double sd = j < 3 ? s_.position_noise_m : s_.velocity_noise_m_s;
        if (noise && (s_.position_noise_m > 0.0 || s_.velocity_noise_m_s > 0.0)) {
          if (j % 2 == 0) held_noise = normals(3 + j / 2);
          held_[j] += sd * held_noise[j % 2];
        }
      }
      seen_[j] = held_[j];
    }
    ++tick_;
  }

  // The command `delay_` ticks ago (the first command fills the buffer: the motors were
  // already turning at it).
  QuadInput<T> delayed(const QuadInput<T>& u) {
    if (delay_ == 0) return u;
    if (!filled_) {
      for (QuadInput<T>& r : ring_) r = u;
      filled_ = true;
    }
    const QuadInput<T> out = ring_[next_];
    ring_[next_] = u;
    next_ = next_ + 1 == delay_ ? 0 : next_ + 1;
    return out;
  }

  LawHeld law_;
  SensingParams s_;
  bool active_;
  bool linear_ = false;
  double T_;
  double a_gyro_ = 1.0, a_dterm_ = 1.0, a_lag_ = 1.0, a_hold_ = 1.0;
  double white_gyro_ = 0.0, walk_gyro_ = 0.0;
  int hold_ = 1, delay_ = 0;
  std::array<std::uint64_t, kLanes> keys_{};
  std::array<T, kRateChannels> gyro_{}, dterm_{}, bias_{};
  std::array<T, kEstimateChannels> lag_{};
  std::array<T, kHeldChannels> held_{}, hold_lag_{};
  std::vector<QuadInput<T>> ring_;
  bool filled_ = false;
  int next_ = 0;
  std::uint64_t tick_ = 0;
  QuadState<T> seen_;
};

}  // namespace quadtune
