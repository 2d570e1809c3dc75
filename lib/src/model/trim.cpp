#include "quadtune/model/trim.hpp"

#include <cmath>

#include "quadtune/model/rotor.hpp"

namespace quadtune {

HoverTrim hover_trim(const VehicleParams& v, double mass, double x, double y, double z,
                     double psi) {
  HoverTrim trim;
  trim.rotor_speed_rad_s = std::sqrt(mass * kGravity / (4.0 * v.lift_coefficient));
  trim.voltage = holding_voltage(v.motor, trim.rotor_speed_rad_s);
  trim.state.setZero();
  trim.state[idx::x] = x;
  trim.state[idx::y] = y;
  trim.state[idx::z] = z;
  trim.state[idx::psi] = psi;
  trim.state.tail<4>().setConstant(trim.rotor_speed_rad_s);
  return trim;
}

}  // namespace quadtune
