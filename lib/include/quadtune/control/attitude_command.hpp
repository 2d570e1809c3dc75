// From the outer loop's thrust-direction demand (ux, uy) to desired roll and pitch (thesis 3.5):
//   φd = asin( ux sψd − uy cψd ),   θd = asin( (ux cψd + uy sψd) / cφd ),
// with the arguments clamped to [−1, 1]. The tilt limit acts on the thrust vector's angle from
// vertical (not on each angle): |(ux, uy)| <= sin(tilt_max), scaled along its direction so the
// vehicle still flies toward the target when limited.
#pragma once

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

#include "quadtune/scalar.hpp"

namespace quadtune {

template <typename T>
struct TiltCommandT {
  T phi_rad{0.0};
  T theta_rad{0.0};
  MaskOf<T> limited{};
};
using TiltCommand = TiltCommandT<double>;

// sin ψd and cos ψd of the desired heading, recomputed only when ψd changes: a piecewise or
// pulse heading holds for seconds, and a tick then takes no sincos. Keyed on the bits of ψd
// (−0 and +0 have sines of their own sign; a NaN heading recomputes, and gives NaN).
class HeadingTrig {
 public:
  void at(double psi_d) {
    const std::uint64_t bits = std::bit_cast<std::uint64_t>(psi_d);
    if (bits == bits_) return;
    bits_ = bits;
    sin_ = std::sin(psi_d);
    cos_ = std::cos(psi_d);
  }
  double sin() const { return sin_; }
  double cos() const { return cos_; }

 private:
  std::uint64_t bits_ = std::bit_cast<std::uint64_t>(0.0);
  double sin_ = 0.0, cos_ = 1.0;
};

// sin_max_tilt is sin of the tilt limit (precomputed by the caller: this runs every tick);
// `heading` holds sin ψd and cos ψd.
template <typename T>
TiltCommandT<T> attitude_from_thrust_direction(T ux, T uy, const HeadingTrig& heading,
                                               double sin_max_tilt) {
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
  const double s = heading.sin(), co = heading.cos();
  const T sin_phi = clamp_value(T(ux * s - uy * co), -1.0, 1.0);
  c.phi_rad = asin(sin_phi);
  const T cos_phi = sqrt(T(1.0) - sin_phi * sin_phi);  // cos(asin(a)), φd in [−90°, 90°]
  c.theta_rad = asin(clamp_value(T((ux * co + uy * s) / cos_phi), -1.0, 1.0));
  return c;
}

}  // namespace quadtune
