#include "quadtune/model/vehicle.hpp"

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

}  // namespace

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
  // The rotors must be able to hold the vehicle up: 4 Kp ωmax² > m g.
  const double w_max = max_rotor_speed(m);
  return check(4.0 * v.lift_coefficient * w_max * w_max > v.mass * kGravity, "motor.max_voltage",
               m.max_voltage, "a voltage whose rotor speed lifts the vehicle (thrust > weight)",
               why);
}

double steady_state_rotor_speed(const MotorParams& m, double voltage) {
  const double c = m.b * voltage - m.beta0;  // β2 ω² + β1 ω − c = 0
  if (c <= 0.0) return 0.0;
  if (m.beta2 == 0.0) return c / m.beta1;
  return (-m.beta1 + std::sqrt(m.beta1 * m.beta1 + 4.0 * m.beta2 * c)) / (2.0 * m.beta2);
}

}  // namespace quadtune
