// From the outer loop's thrust-direction demand (ux, uy) to desired roll and pitch (thesis 3.5):
//   φd = asin( ux sψd − uy cψd ),   θd = asin( (ux cψd + uy sψd) / cφd ),
// with the arguments clamped to [−1, 1]. The tilt limit acts on the thrust vector's angle from
// vertical (not on each angle): |(ux, uy)| <= sin(tilt_max), scaled along its direction so the
// vehicle still flies toward the target when limited.
#pragma once

#include <algorithm>
#include <cmath>

namespace quadtune {

struct TiltCommand {
  double phi_rad = 0.0;
  double theta_rad = 0.0;
  bool limited = false;
};

// sin_max_tilt is sin of the tilt limit (precomputed by the caller: this runs every tick).
inline TiltCommand attitude_from_thrust_direction(double ux, double uy, double psi_d,
                                                  double sin_max_tilt) {
  TiltCommand c;
  const double n = std::sqrt(ux * ux + uy * uy), n_max = sin_max_tilt;
  if (n > n_max) {
    ux *= n_max / n;
    uy *= n_max / n;
    c.limited = true;
  }
  const double s = std::sin(psi_d), co = std::cos(psi_d);
  const double sin_phi = std::clamp(ux * s - uy * co, -1.0, 1.0);
  c.phi_rad = std::asin(sin_phi);
  const double cos_phi = std::sqrt(1.0 - sin_phi * sin_phi);  // cos(asin(a)), φd in [−90°, 90°]
  c.theta_rad = std::asin(std::clamp((ux * co + uy * s) / cos_phi, -1.0, 1.0));
  return c;
}

}  // namespace quadtune
