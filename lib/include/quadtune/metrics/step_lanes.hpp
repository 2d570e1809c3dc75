// The step-response metrics of the steps a mission measures at once — at most one an axis: x, y,
// z and ψ — updated together in SIMD lanes, one lane an axis. Each lane performs
// StepMetrics::add_in_segment's operations on its step's accumulators, as selects where that
// function branches, so every figure is the one add_in_segment gives, bit for bit
// (tests/sim_test.cpp holds a mission's to their definition).
//
// A step is loaded into its axis's lane when its segment begins and stored back into its
// StepMetrics when the segment ends (StepSchedule says when); metrics() reads the lanes still
// measuring at the end.
#pragma once

#include <array>
#include <cstddef>
#include <limits>
#include <vector>

#include "quadtune/metrics/step_metrics.hpp"
#include "quadtune/simd/lane_math.hpp"

namespace quadtune {

class StepLanes {
 public:
  // Four lanes a vector where the build has 256-bit vectors, else two vectors of two (SSE2).
  static constexpr int kWidth = kLaneWidth >= 4 ? 4 : 2;
  static constexpr int kVectors = 4 / kWidth;
  using L = Lanes<kWidth>;
  using Mask = LaneMask<kWidth>;

  StepLanes() { clear(); }

  // No lane measures.
  void clear() {
    for (Group& g : groups_) g = Group{};
    index_.fill(kNone);
  }

  // Lane `axis` measures steps[index] from its next sample on, continuing from the accumulators
  // the step holds.
  void load(int axis, std::size_t index, StepMetrics& s) {
    s.start();  // what add_in_segment's first sample sets
    const double height = s.height_;
    if (height == 0.0) return;  // add_in_segment takes nothing else from it: no lane
    Group& g = groups_[axis / kWidth];
    const int i = axis % kWidth;
    index_[axis] = index;
    g.loaded = true;
    const double direction = height > 0.0 ? 1.0 : -1.0;
    g.from.set(i, s.from);
    g.to.set(i, s.to);
    g.height.set(i, height);
    g.band.set(i, s.band_);
    g.direction.set(i, direction);
    g.signed_extreme.set(i, direction * s.extreme_);  // a sign change: exact
    g.t10.set(i, s.t10_);
    g.t90.set(i, s.t90_);
    g.overshoot_pct.set(i, s.overshoot_pct);
    g.last_outside.set(i, s.last_outside_);
    g.steady_state_error.set(i, s.steady_state_error);
    g.outside_at_end.set(i, s.outside_at_end_);
  }

  // Writes each loaded lane's accumulators into steps[its index], and frees the lanes.
  void store(std::vector<StepMetrics>& steps) {
    write(steps);
    clear();
  }
  // The same without freeing them: what the steps hold if the flight ended now.
  void write(std::vector<StepMetrics>& steps) const {
    for (int axis = 0; axis < 4; ++axis) {
      if (index_[axis] == kNone) continue;
      const Group& g = groups_[axis / kWidth];
      const int i = axis % kWidth;
      StepMetrics& s = steps[index_[axis]];
      s.extreme_ = g.direction[i] * g.signed_extreme[i];
      s.t10_ = g.t10[i];
      s.t90_ = g.t90[i];
      s.overshoot_pct = g.overshoot_pct[i];
      s.last_outside_ = g.last_outside[i];
      s.steady_state_error = g.steady_state_error[i];
      s.outside_at_end_ = g.outside_at_end[i];
    }
  }

  // One sample at t over dt: y holds the measured rows x, y, z, ψ (lanes 0–3).
  void add(double t, const std::array<double, 4>& y, double dt) {
    for (int v = 0; v < kVectors; ++v) {
      if (!groups_[v].loaded) continue;  // e.g. a helix: no step on x, y (or any axis)
      L yv;
      for (int i = 0; i < kWidth; ++i) yv.set(i, y[v * kWidth + i]);
      groups_[v].add(t, yv, dt);
    }
  }

 private:
  static constexpr std::size_t kNone = static_cast<std::size_t>(-1);

  // A free lane computes on its defaults, which never make a new extreme, and is never stored.
  struct Group {
    L from{0.0}, to{0.0}, height{1.0}, band{0.0};
    // ±1: the step's direction, and the extreme so far times it, so that "beyond every earlier
    // sample in the step's direction" is one comparison in every lane (+inf: never).
    L direction{1.0}, signed_extreme{std::numeric_limits<double>::infinity()};
    L t10{-1.0}, t90{-1.0}, overshoot_pct{0.0}, last_outside{0.0}, steady_state_error{0.0};
    Mask outside_at_end{true};
    bool loaded = false;  // a lane of it measures

    // add_in_segment in every lane.
    void add(double t, const L& y, double dt) {
      // frac's only candidates for a new crossing or maximum (add_in_segment).
      const L signed_y = direction * y;
      const Mask beyond = signed_y > signed_extreme;
      // Only until the responses stop making new extremes (past the first peak, none does):
      // a branch the predictor learns, which spares the quotient and four selects a sample.
      if (any_lane(beyond)) {
        const L frac = (y - from) / height;  // 0 before the step, 1 on target
        signed_extreme = select(beyond, signed_y, signed_extreme);
        t10 = select(beyond && t10 < L(0.0) && frac >= L(0.1), L(t), t10);
        t90 = select(beyond && t90 < L(0.0) && frac >= L(0.9), L(t), t90);
        overshoot_pct =
            select(beyond, max(overshoot_pct, L(100.0) * (frac - L(1.0))), overshoot_pct);
      }
      const L error = y - to;
      outside_at_end = abs_value(error) > band;
      last_outside = select(outside_at_end, L(t + dt), last_outside);
      steady_state_error = error;
    }
  };

  std::array<Group, kVectors> groups_;
  std::array<std::size_t, 4> index_;  // per axis: the step its lane measures, or kNone
};

}  // namespace quadtune
