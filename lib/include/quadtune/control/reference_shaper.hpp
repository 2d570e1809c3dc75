// Smooth references for the controllers that need derivatives (backstepping, adaptive): analytic
// signals (constant, ramp, sine) pass through with their exact derivatives; steps and pulses go
// through a critically damped pre-filter (prefilter.hpp) of bandwidth ωn, which gives r, ṙ, r̈.
#pragma once

#include "quadtune/reference/prefilter.hpp"
#include "quadtune/reference/scenario.hpp"

namespace quadtune {

struct SmoothReference {
  SignalSample x, y, z, psi, phi, theta;
};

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

  // The shaped reference at time t; dt is the time since the previous call.
  const SmoothReference& update(double t, double dt) {
    const double h = started_ ? dt : 0.0;
    started_ = true;
    out_.x = shape(ref_.x, fx_, t, h);
    out_.y = shape(ref_.y, fy_, t, h);
    out_.z = shape(ref_.z, fz_, t, h);
    out_.psi = shape(ref_.psi, fpsi_, t, h);
    if (ref_.attitude_mode) {
      out_.phi = shape(ref_.phi, fphi_, t, h);
      out_.theta = shape(ref_.theta, ftheta_, t, h);
    }
    return out_;
  }

 private:
  static SignalSample shape(const Signal& s, ReferencePrefilter& f, double t, double dt) {
    const SignalSample raw = s.at(t);
    if (!s.has_steps()) return raw;
    return dt > 0.0 ? f.step(raw.value, dt) : f.sample(raw.value);
  }

  const QuadReference& ref_;
  ReferencePrefilter fx_, fy_, fz_, fpsi_, fphi_, ftheta_;
  SmoothReference out_;
  bool started_ = false;
};

}  // namespace quadtune
