// A mission's references sampled step after step, each signal re-evaluated only when its sample
// can have changed. A constant holds forever and a piecewise signal holds its value on
// [t_k, t_k+1) (signal.hpp; its switching times increase, as Signal::piecewise requires and the
// config loader checks), so between switching times the last sample is the sample: the
// values are exactly sample_references(reference, t)'s, at any t, in any order. A pulse holds
// from a sample until just before its next edge (pulse_hold); ramps and sines are evaluated at
// every call.
//
//   ReferenceCursor cursor(scenario.reference);
//   const QuadReferenceSample& r = cursor.at(t);   // valid until the next call
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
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
  // Out of line: inlined into the Jet flights' step it cost them instructions, and the double
  // flights called it anyway.
  [[gnu::noinline]] const QuadReferenceSample& at(double t) {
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

  // Out of line: it runs only when a sample changes, and inlined into refresh() it kept
  // quadtune-sim's compiler from inlining refresh() into at() (four calls a step).
  [[gnu::noinline]] static Hold hold_at(const Signal& s, double t) {
    constexpr double kInf = std::numeric_limits<double>::infinity();
    switch (s.kind) {
      case Signal::Kind::kConstant:
        return {-kInf, kInf};
      case Signal::Kind::kPiecewise: {
        const size_t k = s.piecewise_index(t);  // the value's index
        return {k > 0 ? s.times_s[k - 1] : -kInf, k < s.times_s.size() ? s.times_s[k] : kInf};
      }
      case Signal::Kind::kPulse:
        return pulse_hold(s, t);
      default:
        return {};
    }
  }

  // A pulse (Signal::pulse_value) is 0 before its delay, then high on [nP, nP + wP) and low on
  // [nP + wP, (n + 1)P) of the time since the delay. Its sample at t holds from t until `margin`
  // before the next edge: for a later t' short of that, pulse_value's rounded since/P has the
  // same floor n and its rounded phase stays on the same side of wP (each operation is monotone
  // in t', and their rounding is a few ulps of the time scale, far below the margin). Within the
  // margin, every call evaluates, so a held sample is always the one pulse_value gives
  // (tests/reference_test.cpp, which fails with a margin of 0).
  static Hold pulse_hold(const Signal& s, double t) {
    const double P = s.period_s, d = s.delay_s, w = s.width_fraction;
    if (!(std::isfinite(t) && std::isfinite(P) && P > 0.0 && std::isfinite(d) && std::isfinite(w)))
      return {};
    if (t < d) return {-std::numeric_limits<double>::infinity(), d};  // low before the delay
    const double since = t - d;
    const double n = std::floor(since / P);
    const bool high = since - P * n < w * P;
    const double edge = d + (high ? n + w : n + 1.0) * P;  // the next edge (about)
    const double margin = 1e-9 * std::max({std::abs(t), std::abs(d), P, 1.0});
    return {t, edge - margin};  // empty when t is within the margin of the edge
  }

  std::array<const Signal*, 6> signals_;  // x, y, z, psi, phi, theta
  bool attitude_mode_;
  std::array<Hold, 6> hold_{};
  QuadReferenceSample sample_{};
};

}  // namespace quadtune
