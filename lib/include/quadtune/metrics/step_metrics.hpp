// Step-response metrics of one step of a piecewise reference, accumulated sample by sample over
// the segment that follows the step (SPEC §6): overshoot [%], 10–90 % rise time [s], 2 % settling
// time [s] and steady-state error (at the end of the segment).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "quadtune/reference/signal.hpp"

namespace quadtune {

struct StepMetrics {
  std::string axis;            // "x", "y", "z", "psi"
  double time_s = 0.0;         // when the reference stepped
  double from = 0.0;           // reference before the step
  double to = 0.0;             // reference after the step
  double segment_end_s = 0.0;  // next step or end of the run
  double overshoot_pct = 0.0;
  double steady_state_error = 0.0;  // output − reference at the end of the segment

  // 10–90 % rise time [s]; < 0: never reached 90 %.
  double rise_time_s() const { return (t10_ >= 0.0 && t90_ >= 0.0) ? t90_ - t10_ : -1.0; }
  // 2 % settling time [s] from the step; < 0: did not settle within the segment.
  double settling_time_s() const { return outside_at_end_ ? -1.0 : last_outside_ - time_s; }

  // Internal accumulators.
  double t10_ = -1.0, t90_ = -1.0, last_outside_ = 0.0;
  bool started_ = false, outside_at_end_ = true;
  double height_ = 0.0, band_ = 0.0;  // to − from and the 2 % band, taken at the first sample
  double extreme_ = 0.0;              // the output furthest in the step's direction so far

  // What the first sample sets, from the step alone (once; step_lanes.hpp calls it too).
  void start() {
    if (started_) return;
    started_ = true;
    height_ = to - from;
    band_ = 0.02 * std::abs(height_);
    constexpr double kInfinity = std::numeric_limits<double>::infinity();
    extreme_ = height_ > 0.0 ? -kInfinity : kInfinity;
  }

  // Feed the output y at time t (only t in [time_s, segment_end_s) counts).
  void add(double t, double y, double dt) {
    if (t < time_s || t >= segment_end_s) return;
    add_in_segment(t, y, dt);
  }

  // The same for a t the caller knows is in [time_s, segment_end_s) (mission_accumulator.hpp).
  void add_in_segment(double t, double y, double dt) {
    start();
    const double h = height_;
    if (h == 0.0) return;
    // frac = (y − from) / h is monotone in y (rounding keeps the order of y − from and of its
    // quotient by h), so the 10 % and 90 % crossings and the overshoot, which depend on frac's
    // first crossing and its maximum, can change only at a sample beyond every earlier one in the
    // step's direction: only there is the quotient taken. The figures are those of every sample.
    if (h > 0.0 ? y > extreme_ : y < extreme_) {
      extreme_ = y;
      const double frac = (y - from) / h;  // 0 before the step, 1 on target
      if (t10_ < 0.0 && frac >= 0.1) t10_ = t;
      if (t90_ < 0.0 && frac >= 0.9) t90_ = t;
      overshoot_pct = std::max(overshoot_pct, 100.0 * (frac - 1.0));
    }
    const bool outside = std::abs(y - to) > band_;
    if (outside) last_outside_ = t + dt;
    outside_at_end_ = outside;
    steady_state_error = y - to;
  }
};

}  // namespace quadtune
