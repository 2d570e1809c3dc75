// Smooth references for the controllers that need derivatives (backstepping, adaptive): analytic
// signals (constant, ramp, sine) pass through with their exact derivatives; steps and pulses go
// through a critically damped pre-filter (prefilter.hpp) of bandwidth ωn, which gives r, ṙ, r̈.
#pragma once

#include "quadtune/reference/prefilter.hpp"
#include "quadtune/reference/scenario.hpp"

namespace quadtune {

// The shaped references: the same axes as the raw sample they come from.
using SmoothReference = QuadReferenceSample;

class ReferenceShaper {
 public:
  ReferenceShaper(const QuadReference& ref, double bandwidth_rad_s)
      : ref_(ref),
        fx_(bandwidth_rad_s),
        fy_(bandwidth_rad_s),
        fz_(bandwidth_rad_s),
        fpsi_(bandwidth_rad_s),
        fphi_(bandwidth_rad_s),
        ftheta_(bandwidth_rad_s) {}

  // Starts every filter at the reference's value at t0 (no initial transient of the filter).
  void reset(double t0) {
    fx_.reset(ref_.x.at(t0).value);
    fy_.reset(ref_.y.at(t0).value);
    fz_.reset(ref_.z.at(t0).value);
    fpsi_.reset(ref_.psi.at(t0).value);
    fphi_.reset(ref_.phi.at(t0).value);
    ftheta_.reset(ref_.theta.at(t0).value);
    started_ = false;
  }

  // The shaped references given the raw ones at this call (sample_references); dt is the time
  // since the previous call.
  const SmoothReference& update(const QuadReferenceSample& raw, double dt) {
    const double h = started_ ? dt : 0.0;
    started_ = true;
    out_.x = shape(ref_.x, raw.x, fx_, h);
    out_.y = shape(ref_.y, raw.y, fy_, h);
    out_.z = shape(ref_.z, raw.z, fz_, h);
    out_.psi = shape(ref_.psi, raw.psi, fpsi_, h);
    if (ref_.attitude_mode) {
      out_.phi = shape(ref_.phi, raw.phi, fphi_, h);
      out_.theta = shape(ref_.theta, raw.theta, ftheta_, h);
    }
    return out_;
  }

 private:
  static SignalSample shape(const Signal& s, const SignalSample& raw, ReferencePrefilter& f,
                            double dt) {
    if (!s.has_steps()) return raw;
    return dt > 0.0 ? f.step(raw.value, dt) : f.sample(raw.value);
  }

  const QuadReference& ref_;
  ReferencePrefilter fx_, fy_, fz_, fpsi_, fphi_, ftheta_;
  SmoothReference out_;
  bool started_ = false;
};

}  // namespace quadtune
