#include "quadtune/model/vehicle.hpp"

#include <Eigen/Dense>

#include <cmath>
#include <sstream>

namespace quadtune {
namespace {

bool check(bool ok, const char* name, double value, const char* expected, std::string* why) {
  if (ok) return true;
  if (why) {
    std::ostringstream os;
    os << name << ": expected " << expected << ", got " << value;
    *why = os.str();
  }
  return false;
}

bool positive(const char* name, double value, std::string* why) {
  return check(std::isfinite(value) && value > 0.0, name, value, "a positive finite number", why);
}

bool non_negative(const char* name, double value, std::string* why) {
  return check(std::isfinite(value) && value >= 0.0, name, value, "a finite number >= 0", why);
}

// Four distinct rotors, yaw signs ±1, and an allocation of full rank: the map from the four ω²
// to (U1, U2, U3, U4) must be invertible (its determinant, with rows of unit scale, not ~0).
bool layout_is_valid(const RotorLayout& l, std::string* why) {
  for (int i = 0; i < 4; ++i) {
    if (!check(std::isfinite(l.roll[i]) && std::isfinite(l.pitch[i]) &&
                   std::abs(l.roll[i]) <= 100.0 && std::abs(l.pitch[i]) <= 100.0,
               "layout/rotors", l.roll[i], "finite rotor positions within 100 arm lengths", why))
      return false;
    if (!check(l.yaw[i] == 1.0 || l.yaw[i] == -1.0, "layout/rotors", l.yaw[i],
               "a yaw sign of 1 or -1", why))
      return false;
    for (int j = 0; j < i; ++j)
      if (!check(std::hypot(l.roll[i] - l.roll[j], l.pitch[i] - l.pitch[j]) > 1e-3, "layout/rotors",
                 static_cast<double>(i + 1), "four distinct rotor positions", why))
        return false;
  }
  // Equal rotor speeds must hover (the trim, hover_trim): the centre of mass at the rotors'
  // centroid, two rotors turning each way.
  double roll = 0.0, pitch = 0.0, yaw = 0.0;
  for (int i = 0; i < 4; ++i) roll += l.roll[i], pitch += l.pitch[i], yaw += l.yaw[i];
  if (!check(std::abs(roll) < 1e-9 && std::abs(pitch) < 1e-9 && yaw == 0.0, "layout/rotors",
             std::hypot(roll, pitch),
             "the centre of mass at the rotors' centroid and two rotors turning each way", why))
    return false;
  Eigen::Matrix4d m;
  for (int i = 0; i < 4; ++i) m.col(i) << 1.0, l.roll[i], l.pitch[i], l.yaw[i];
  return check(std::abs(m.determinant()) > 1e-6, "layout/rotors", m.determinant(),
               "rotors whose thrusts and torques are independent (a full-rank allocation)", why);
}

}  // namespace

RotorLayout plus_layout() {
  return RotorLayout{};
}

RotorLayout x_layout() {
  // PX4's quad X (and the x500 model's rotors 0–3): front-right, rear-left, front-left,
  // rear-right at 45° from the x axis; rotors 1 and 2 turn counter-clockwise.
  const double c = std::sqrt(0.5);
  RotorLayout l;
  l.frame = RotorFrame::kX;
  l.roll = {-c, c, c, -c};
  l.pitch = {-c, c, -c, c};
  l.yaw = {-1.0, -1.0, 1.0, 1.0};
  return l;
}

RotorLayout custom_layout(const std::array<double, 4>& x_m, const std::array<double, 4>& y_m,
                          const std::array<double, 4>& yaw_sign, double arm_length_m) {
  RotorLayout l;
  l.frame = RotorFrame::kCustom;
  for (int i = 0; i < 4; ++i) {
    l.roll[i] = y_m[i] / arm_length_m;
    l.pitch[i] = -x_m[i] / arm_length_m;
    l.yaw[i] = yaw_sign[i];
  }
  return l;
}

bool validate(const VehicleParams& v, std::string* why) {
  const MotorParams& m = v.motor;
  if (!(positive("mass", v.mass, why) && positive("arm_length", v.arm_length, why) &&
        positive("Ix", v.Ix, why) && positive("Iy", v.Iy, why) && positive("Iz", v.Iz, why) &&
        non_negative("Kfax", v.Kfax, why) && non_negative("Kfay", v.Kfay, why) &&
        non_negative("Kfaz", v.Kfaz, why) && non_negative("Kfdx", v.Kfdx, why) &&
        non_negative("Kfdy", v.Kfdy, why) && non_negative("Kfdz", v.Kfdz, why) &&
        positive("lift_coefficient", v.lift_coefficient, why) &&
        positive("drag_coefficient", v.drag_coefficient, why) &&
        non_negative("rotor_inertia", v.rotor_inertia, why) && positive("motor.b", m.b, why) &&
        non_negative("motor.beta0", m.beta0, why) && non_negative("motor.beta1", m.beta1, why) &&
        non_negative("motor.beta2", m.beta2, why) &&
        positive("motor.max_voltage", m.max_voltage, why)))
    return false;
  if (m.beta1 == 0.0 && m.beta2 == 0.0)
    return check(false, "motor.beta1", m.beta1, "beta1 or beta2 > 0 (a bounded rotor speed)", why);
  if (m.model == RotorModel::kFirstOrder) {
    // Time constants within (0, 1] s: a rotor slower than that is no quadrotor's.
    const auto time_constant = [&](const char* name, double tau) {
      return check(std::isfinite(tau) && tau > 0.0 && tau <= 1.0, name, tau,
                   "a time constant in (0, 1] s", why);
    };
    if (!(time_constant("motor.time_constant_up_s", m.time_constant_up_s) &&
          time_constant("motor.time_constant_down_s", m.time_constant_down_s) &&
          positive("motor.max_speed_rad_s", m.max_speed_rad_s, why)))
      return false;
    if (!check(m.max_speed_rad_s <= 1e5, "motor.max_speed_rad_s", m.max_speed_rad_s,
               "at most 1e5 rad/s", why))
      return false;
  }
  if (!layout_is_valid(v.layout, why)) return false;
  if (const std::string w = sensing_invalid(v.sensing); !w.empty()) {
    if (why) *why = w;
    return false;
  }
  // The rotors must be able to hold the vehicle up: 4 Kp ωmax² > m g.
  const double w_max = max_rotor_speed(m);
  const bool first_order = m.model == RotorModel::kFirstOrder;
  return check(4.0 * v.lift_coefficient * w_max * w_max > v.mass * kGravity,
               first_order ? "motor.max_speed_rad_s" : "motor.max_voltage",
               first_order ? m.max_speed_rad_s : m.max_voltage,
               first_order ? "a rotor speed that lifts the vehicle (thrust > weight)"
                           : "a voltage whose rotor speed lifts the vehicle (thrust > weight)",
               why);
}

double steady_state_rotor_speed(const MotorParams& m, double voltage) {
  const double c = m.b * voltage - m.beta0;  // β2 ω² + β1 ω − c = 0
  if (c <= 0.0) return 0.0;
  if (m.beta2 == 0.0) return c / m.beta1;
  return (-m.beta1 + std::sqrt(m.beta1 * m.beta1 + 4.0 * m.beta2 * c)) / (2.0 * m.beta2);
}

}  // namespace quadtune
