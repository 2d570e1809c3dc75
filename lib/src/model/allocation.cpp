#include "quadtune/model/allocation.hpp"

#include <Eigen/Dense>

#include <cmath>

namespace quadtune {

AllocationFactors::AllocationFactors(const VehicleParams& v)
    : collective(1.0 / (4.0 * v.lift_coefficient)),
      roll_pitch(1.0 / (2.0 * v.lift_coefficient)),
      yaw(1.0 / (4.0 * v.drag_coefficient)),
      frame(v.layout.frame) {
  if (frame == RotorFrame::kPlus) return;
  // The forward map ω² → (U1, U2, U3, U4) (virtual_inputs), inverted; validate() has checked
  // that it is of full rank.
  const RotorLayout& l = v.layout;
  Eigen::Matrix4d m;
  for (int i = 0; i < 4; ++i)
    m.col(i) << v.lift_coefficient, v.lift_coefficient * l.roll[i], v.lift_coefficient * l.pitch[i],
        v.drag_coefficient * l.yaw[i];
  const Eigen::Matrix4d inverse = m.inverse();
  for (int i = 0; i < 4; ++i) {
    for (int k = 0; k < 4; ++k) share[i][k] = inverse(i, k);
    yaw_sign[i] = l.yaw[i];
    yaw_share += std::abs(inverse(i, 3)) / 4.0;
  }
}

}  // namespace quadtune
