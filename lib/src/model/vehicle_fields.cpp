#include "quadtune/model/vehicle_fields.hpp"

#include <array>

namespace quadtune {
namespace {

#define QT_FIELD(path, member)                                 \
  VehicleField {                                               \
    path, [](VehicleParams& v) -> double& { return v.member; } \
  }

const std::array kFields = {
    QT_FIELD("mass", mass),
    QT_FIELD("arm_length", arm_length),
    QT_FIELD("Ix", Ix),
    QT_FIELD("Iy", Iy),
    QT_FIELD("Iz", Iz),
    QT_FIELD("Kfax", Kfax),
    QT_FIELD("Kfay", Kfay),
    QT_FIELD("Kfaz", Kfaz),
    QT_FIELD("Kfdx", Kfdx),
    QT_FIELD("Kfdy", Kfdy),
    QT_FIELD("Kfdz", Kfdz),
    QT_FIELD("lift_coefficient", lift_coefficient),
    QT_FIELD("drag_coefficient", drag_coefficient),
    QT_FIELD("rotor_inertia", rotor_inertia),
    QT_FIELD("motor.b", motor.b),
    QT_FIELD("motor.beta0", motor.beta0),
    QT_FIELD("motor.beta1", motor.beta1),
    QT_FIELD("motor.beta2", motor.beta2),
    QT_FIELD("motor.max_voltage", motor.max_voltage),
    QT_FIELD("motor.time_constant_up_s", motor.time_constant_up_s),
    QT_FIELD("motor.time_constant_down_s", motor.time_constant_down_s),
    QT_FIELD("motor.max_speed_rad_s", motor.max_speed_rad_s),
};

#undef QT_FIELD

}  // namespace

std::span<const VehicleField> vehicle_fields() {
  return kFields;
}

const VehicleField* find_vehicle_field(std::string_view name) {
  for (const VehicleField& f : kFields)
    if (f.name == name) return &f;
  return nullptr;
}

}  // namespace quadtune
