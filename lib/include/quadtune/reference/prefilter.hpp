// A critically damped second-order reference pre-filter (SPEC §4.2: "steps and pulses are
// pre-filtered so their derivatives exist"):
//   r̈f = ωn² (r − rf) − 2 ωn ṙf,
// discretised exactly for a reference held constant over each controller period, so it is
// unconditionally stable for any period. A step of height h then reaches 0.9 h after 3.89/ωn s
// with no overshoot. Written for any scalar: the backstepping command filter runs it on
// set-points that carry derivatives (ceres::Jet).
#pragma once

#include <array>
#include <cmath>

#include "quadtune/reference/signal.hpp"

namespace quadtune {

template <typename T>
class ReferencePrefilterT {
 public:
  explicit ReferencePrefilterT(double natural_frequency_rad_s = 4.0)
      : wn_(natural_frequency_rad_s) {}

  void reset(const T& value) {
    value_ = value;
    rate_ = T(0.0);
  }

  // Advance by dt [s] with the raw reference r held, return the filtered sample at the end.
  SignalSampleT<T> step(const T& r, double dt) {
    const T e0 = value_ - r, de0 = rate_;
    if (dt != cached_dt_) {  // the period is fixed in a run: one exp per run, not per tick
      cached_dt_ = dt;
      cached_decay_ = std::exp(-wn_ * dt);
    }
    const double decay = cached_decay_;
    const T a = de0 + wn_ * e0;
    const T e = (e0 + a * dt) * decay;  // exact solution of ë + 2ωn ė + ωn² e = 0
    const T de = (de0 - wn_ * a * dt) * decay;
    value_ = r + e;
    rate_ = de;
    return sample(r);
  }

  SignalSampleT<T> sample(const T& r) const {
    return {value_, rate_, -wn_ * wn_ * (value_ - r) - 2.0 * wn_ * rate_};
  }

  // The continuous-time state derivative (ṙf, r̈f) with input r: the filter as an ODE, for the
  // continuous-time linearization of a law that runs it.
  std::array<T, 2> state_rate(const T& r) const { return {rate_, sample(r).accel}; }

  double natural_frequency() const { return wn_; }
  // The filter's state (value, rate), for linearization.
  const T& value() const { return value_; }
  const T& rate() const { return rate_; }
  void set_state(const T& value, const T& rate) {
    value_ = value;
    rate_ = rate;
  }

 private:
  double wn_;
  T value_ = T(0.0);
  T rate_ = T(0.0);
  double cached_dt_ = -1.0, cached_decay_ = 0.0;
};
using ReferencePrefilter = ReferencePrefilterT<double>;

}  // namespace quadtune
