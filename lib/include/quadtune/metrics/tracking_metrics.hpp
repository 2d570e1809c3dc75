// Metrics of a single-output tracking run (the MRAC and rotor examples): error integrals of the
// tracking error, control effort and the control's total variation Σ|u(tk) − u(tk−1)|, which
// measures chattering.
#pragma once

#include <cmath>

#include "quadtune/metrics/error_integrals.hpp"

namespace quadtune {

struct TrackingMetrics {
  ErrorIntegrals error;  // tracking error (y − ym, or ω − ωd)
  double final_error = 0.0;
  double effort = 0.0;  // ∫ u² dt
  double control_total_variation = 0.0;
  double duration_s = 0.0;

  void add(double t, double e, double u, double dt) {
    error.add(t, e, dt);
    final_error = e;
    effort += u * u * dt;
    if (started_) control_total_variation += std::abs(u - last_u_);
    last_u_ = u;
    started_ = true;
    duration_s += dt;
  }

 private:
  double last_u_ = 0.0;
  bool started_ = false;
};

}  // namespace quadtune
