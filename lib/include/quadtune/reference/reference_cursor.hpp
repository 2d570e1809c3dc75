// A mission's references sampled step after step, each signal re-evaluated only when its sample
// can have changed. A constant holds forever and a piecewise signal holds its value on
// [t_k, t_k+1) (signal.hpp; its switching times increase, as Signal::piecewise requires and the
// config loader checks), so between switching times the last sample is the sample: the
// values are exactly sample_references(reference, t)'s, at any t, in any order. Ramps, sines and
// pulses are evaluated at every call (a pulse's edges come from a floor whose rounding an edge
// time computed here might not match; holding it between edges, 1e-9 of the time scale away
// from them, was measured: 0.3 M of quadtune-sim's 195.5 M instructions on aerodrome).
//
//   ReferenceCursor cursor(scenario.reference);
//   const QuadReferenceSample& r = cursor.at(t);   // valid until the next call
#pragma once

#include <array>
#include <limits>

#include "quadtune/reference/scenario.hpp"

namespace quadtune {

class ReferenceCursor {
 public:
  explicit ReferenceCursor(const QuadReference& reference)
      : signals_{&reference.x,   &reference.y,   &reference.z,
                 &reference.psi, &reference.phi, &reference.theta},
        attitude_mode_(reference.attitude_mode) {}

  // The references at t. phi and theta stay zero unless the reference is in attitude mode.
  const QuadReferenceSample& at(double t) {
    refresh(0, t, sample_.x);
    refresh(1, t, sample_.y);
    refresh(2, t, sample_.z);
    refresh(3, t, sample_.psi);
    if (attitude_mode_) {
      refresh(4, t, sample_.phi);
      refresh(5, t, sample_.theta);
    }
    return sample_;
  }

 private:
  // The interval [from_s, until_s) around t on which the signal's sample equals its sample at
  // t; empty for signals evaluated at every call.
  struct Hold {
    double from_s = std::numeric_limits<double>::infinity();
    double until_s = -std::numeric_limits<double>::infinity();
  };

  void refresh(int i, double t, SignalSample& out) {
    const Hold& h = hold_[i];
    if (h.from_s <= t && t < h.until_s) return;  // false for a NaN t: evaluated
    out = signals_[i]->at(t);
    hold_[i] = hold_at(*signals_[i], t);
  }

  static Hold hold_at(const Signal& s, double t) {
    constexpr double kInf = std::numeric_limits<double>::infinity();
    switch (s.kind) {
      case Signal::Kind::kConstant:
        return {-kInf, kInf};
      case Signal::Kind::kPiecewise: {
        const size_t k = s.piecewise_index(t);  // the value's index
        return {k > 0 ? s.times_s[k - 1] : -kInf, k < s.times_s.size() ? s.times_s[k] : kInf};
      }
      default:
        return {};
    }
  }

  std::array<const Signal*, 6> signals_;  // x, y, z, psi, phi, theta
  bool attitude_mode_;
  std::array<Hold, 6> hold_{};
  QuadReferenceSample sample_{};
};

}  // namespace quadtune
