// Which steps of a mission's references take the sample at time t. A step's metrics are taken
// over its segment [time_s, segment_end_s), up to the axis's next step or the end of the run
// (SPEC §6), so at most one step an axis takes a sample, and the set changes only at a step's
// time or a segment's end: it is chosen again only then. Times must not decrease.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <limits>
#include <span>
#include <vector>

#include "quadtune/metrics/step_metrics.hpp"

namespace quadtune {

class StepSchedule {
 public:
  // A step taking samples: its index in the mission's steps and its axis (0–3: x, y, z, ψ).
  struct Measured {
    std::size_t step = 0;
    int axis = 0;
  };

  // Axis a (0–3: x, y, z, ψ) has the step steps[index]; an axis's steps come in time order.
  void add(int axis, std::size_t index) { axis_steps_[axis].push_back(index); }

  // Whether the set can differ at t from the last one chosen; then select(t, ...) chooses
  // again, and measured() is the steps whose segment holds t.
  bool changes_at(double t) const { return t >= next_change_s_; }
  std::span<const Measured> measured() const { return {measured_.data(), count_}; }

  // For each axis, moves past the steps whose segment ended by t; the first left is measured
  // once t reached its time. The set changes next at a measured step's segment end or at the
  // time of a step not reached yet.
  void select(double t, const std::vector<StepMetrics>& steps) {
    count_ = 0;
    next_change_s_ = kNever;
    for (int a = 0; a < 4; ++a) {
      const std::vector<std::size_t>& list = axis_steps_[a];
      std::size_t& k = cursor_[a];
      while (k < list.size() && t >= steps[list[k]].segment_end_s) ++k;
      if (k == list.size()) continue;
      const StepMetrics& s = steps[list[k]];
      if (t >= s.time_s) {
        measured_[count_++] = {list[k], a};
        next_change_s_ = std::min(next_change_s_, s.segment_end_s);
      } else {
        next_change_s_ = std::min(next_change_s_, s.time_s);
      }
    }
  }

 private:
  static constexpr double kNever = std::numeric_limits<double>::infinity();

  std::array<std::vector<std::size_t>, 4> axis_steps_;  // per axis: indices into the steps
  std::array<std::size_t, 4> cursor_{0, 0, 0, 0};       // per axis: its first step not ended
  std::array<Measured, 4> measured_{};
  std::size_t count_ = 0;
  double next_change_s_ = -kNever;  // the first call chooses
};

}  // namespace quadtune
