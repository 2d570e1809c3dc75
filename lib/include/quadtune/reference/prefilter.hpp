// A critically damped second-order reference pre-filter (SPEC §4.2: "steps and pulses are
// pre-filtered so their derivatives exist"):
//   r̈f = ωn² (r − rf) − 2 ωn ṙf,
// discretised exactly for a reference held constant over each controller period, so it is
// unconditionally stable for any period. A step of height h then reaches 0.9 h after 3.89/ωn s
// with no overshoot.
#pragma once

#include <cmath>

#include "quadtune/reference/signal.hpp"

namespace quadtune {

class ReferencePrefilter {
 public:
  explicit ReferencePrefilter(double natural_frequency_rad_s = 4.0)
      : wn_(natural_frequency_rad_s) {}

  void reset(double value) {
    value_ = value;
    rate_ = 0.0;
  }

  // Advance by dt [s] with the raw reference r held, return the filtered sample at the end.
  SignalSample step(double r, double dt) {
    const double e0 = value_ - r, de0 = rate_;
    if (dt != cached_dt_) {  // the period is fixed in a run: one exp per run, not per tick
      cached_dt_ = dt;
      cached_decay_ = std::exp(-wn_ * dt);
    }
    const double decay = cached_decay_;
    const double a = de0 + wn_ * e0;
    const double e = (e0 + a * dt) * decay;  // exact solution of ë + 2ωn ė + ωn² e = 0
    const double de = (de0 - wn_ * a * dt) * decay;
    value_ = r + e;
    rate_ = de;
    return sample(r);
  }

  SignalSample sample(double r) const {
    return {value_, rate_, -wn_ * wn_ * (value_ - r) - 2.0 * wn_ * rate_};
  }

  double natural_frequency() const { return wn_; }
  // The filter's state (value, rate), for linearization.
  double value() const { return value_; }
  double rate() const { return rate_; }
  void set_state(double value, double rate) {
    value_ = value;
    rate_ = rate;
  }

 private:
  double wn_;
  double value_ = 0.0;
  double rate_ = 0.0;
  double cached_dt_ = -1.0, cached_decay_ = 0.0;
};

}  // namespace quadtune
