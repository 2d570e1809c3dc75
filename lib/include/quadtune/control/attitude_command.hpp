// From the outer loop's thrust-direction demand (ux, uy) to desired roll and pitch (thesis 3.5):
//   φd = asin( ux sψd − uy cψd ),   θd = asin( (ux cψd + uy sψd) / cφd ),
// with the arguments clamped to [−1, 1]. The tilt limit acts on the thrust vector's angle from
// vertical (not on each angle): |(ux, uy)| <= sin(tilt_max), scaled along its direction so the
// vehicle still flies toward the target when limited.
#pragma once

#include <algorithm>
#include <cmath>

#include "quadtune/scalar.hpp"

namespace quadtune {

template <typename T>
struct TiltCommandT {
  T phi_rad{0.0};
  T theta_rad{0.0};
  MaskOf<T> limited{};
};
using TiltCommand = TiltCommandT<double>;

// sin_max_tilt is sin of the tilt limit (precomputed by the caller: this runs every tick).
template <typename T>
TiltCommandT<T> attitude_from_thrust_direction(T ux, T uy, double psi_d, double sin_max_tilt) {
  using std::asin;
  using std::sqrt;
  TiltCommandT<T> c;
  const T n2 = ux * ux + uy * uy;
  c.limited = n2 > T(sin_max_tilt * sin_max_tilt);
  if (any_lane(c.limited)) {
    const T scale = select(c.limited, T(T(sin_max_tilt) / sqrt(n2)), T(1.0));
    ux *= scale;
    uy *= scale;
  }
  const double s = std::sin(psi_d), co = std::cos(psi_d);
  const T sin_phi = clamp_value(T(ux * s - uy * co), -1.0, 1.0);
  c.phi_rad = asin(sin_phi);
  const T cos_phi = sqrt(T(1.0) - sin_phi * sin_phi);  // cos(asin(a)), φd in [−90°, 90°]
  c.theta_rad = asin(clamp_value(T((ux * co + uy * s) / cos_phi), -1.0, 1.0));
  return c;
}

}  // namespace quadtune
