// Vehicle parameters of the quadrotor (SPEC §3, thesis Tables 3.1 and 3.2).
//
// A VehicleParams is plain data: the plant uses one, a controller keeps its own nominal copy
// (DESIGN principle 3). `thesis_vehicle()` returns the default vehicle; `validate()` tells why a
// set of parameters is not physical.
//
//   VehicleParams v = thesis_vehicle();
//   v.mass = 0.60;                 // a heavier plant; the controller keeps 0.486
//   std::string why;
//   assert(validate(v, &why));
#pragma once

#include <string>

namespace quadtune {

inline constexpr double kGravity = 9.81;  // [m/s^2], SPEC §1

// Rotor/motor model  dω/dt = b V − β0 − β1 ω − β2 ω²  (thesis 2.37, SPEC §2).
// P is double, or an ensemble's lanes (lanes.hpp: one plant's value per lane).
template <typename P>
struct MotorParamsT {
  P b = 280.19;          // [rad/s^2/V] voltage gain
  P beta0 = 189.63;      // [rad/s^2] constant friction
  P beta1 = 6.0612;      // [1/s] viscous friction
  P beta2 = 0.0122;      // [1/rad] aerodynamic drag on the rotor
  P max_voltage = 12.0;  // [V] not in the thesis; SPEC §2 default
};
using MotorParams = MotorParamsT<double>;

template <typename P>
struct VehicleParamsT {
  P mass = 0.486;                  // [kg]
  P arm_length = 0.25;             // [m] d, centre of mass to rotor axis
  P Ix = 3.8278e-3;                // [kg m^2]
  P Iy = 3.8278e-3;                // [kg m^2]
  P Iz = 7.6566e-3;                // [kg m^2]
  P Kfax = 5.5670e-4;              // [N m s^2/rad^2] rotational aerodynamic friction
  P Kfay = 5.5670e-4;              // [N m s^2/rad^2]
  P Kfaz = 6.3540e-4;              // [N m s^2/rad^2]
  P Kfdx = 5.5670e-4;              // [N s/m] translational drag
  P Kfdy = 5.5670e-4;              // [N s/m]
  P Kfdz = 6.3540e-4;              // [N s/m]
  P lift_coefficient = 2.9842e-5;  // [N s^2/rad^2] Kp: rotor thrust F = Kp ω²
  P drag_coefficient = 3.2320e-7;  // [N m s^2/rad^2] C_D: rotor drag torque C_D ω²
  P rotor_inertia = 2.8385e-5;     // [kg m^2] Jr
  MotorParamsT<P> motor;
};
using VehicleParams = VehicleParamsT<double>;

// f(a.field, b.field) for every parameter of two vehicles, in declaration order (an ensemble
// packs its plants' parameters into lanes with it).
template <typename A, typename B, typename F>
void for_each_parameter(A& a, B& b, F&& f) {
  f(a.mass, b.mass);
  f(a.arm_length, b.arm_length);
  f(a.Ix, b.Ix);
  f(a.Iy, b.Iy);
  f(a.Iz, b.Iz);
  f(a.Kfax, b.Kfax);
  f(a.Kfay, b.Kfay);
  f(a.Kfaz, b.Kfaz);
  f(a.Kfdx, b.Kfdx);
  f(a.Kfdy, b.Kfdy);
  f(a.Kfdz, b.Kfdz);
  f(a.lift_coefficient, b.lift_coefficient);
  f(a.drag_coefficient, b.drag_coefficient);
  f(a.rotor_inertia, b.rotor_inertia);
  f(a.motor.b, b.motor.b);
  f(a.motor.beta0, b.motor.beta0);
  f(a.motor.beta1, b.motor.beta1);
  f(a.motor.beta2, b.motor.beta2);
  f(a.motor.max_voltage, b.motor.max_voltage);
}

// The thesis vehicle (Tables 3.1, 3.2) with Vmax = 12 V.
inline VehicleParams thesis_vehicle() {
  return VehicleParams{};
}

// True when every parameter is finite and physical (masses, inertias, coefficients > 0,
// frictions >= 0, Vmax able to hover); otherwise false with the reason (field name first).
bool validate(const VehicleParams& v, std::string* why);

// Steady-state rotor speed [rad/s] for a constant voltage V: root of b V − β0 − β1 ω − β2 ω² = 0
// (0 when b V <= β0, the rotor stays at rest).
double steady_state_rotor_speed(const MotorParams& m, double voltage);

// Largest reachable rotor speed [rad/s]: the steady state at max_voltage.
inline double max_rotor_speed(const MotorParams& m) {
  return steady_state_rotor_speed(m, m.max_voltage);
}

}  // namespace quadtune
