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

#include <array>
#include <string>

#include "quadtune/model/sensing.hpp"

namespace quadtune {

inline constexpr double kGravity = 9.81;  // [m/s^2], SPEC §1

// How a rotor's speed follows its command.
enum class RotorModel {
  // The thesis DC motor, dω/dt = b V − β0 − β1 ω − β2 ω² (2.37, SPEC §2); input: voltage [V].
  kDcMotor,
  // A first-order lag to ω_cmd = u ω_max with separate time constants up and down (the Gazebo
  // MulticopterMotorModel and most identification papers); input: a command u in [0, 1].
  kFirstOrder,
};

// Rotor/motor parameters of either model.
// P is double, or an ensemble's lanes (lanes.hpp: one plant's value per lane).
template <typename P>
struct MotorParamsT {
  RotorModel model = RotorModel::kDcMotor;
  P b = 280.19;          // [rad/s^2/V] voltage gain
  P beta0 = 189.63;      // [rad/s^2] constant friction
  P beta1 = 6.0612;      // [1/s] viscous friction
  P beta2 = 0.0122;      // [1/rad] aerodynamic drag on the rotor
  P max_voltage = 12.0;  // [V] not in the thesis; SPEC §2 default
  // First-order model: dω/dt = (ω_cmd − ω)/τ, τ = τ_up while ω_cmd > ω, else τ_down.
  P time_constant_up_s = 0.0125;
  P time_constant_down_s = 0.025;
  P max_speed_rad_s = 1000.0;  // ω_max: the speed a full command asks for
};
using MotorParams = MotorParamsT<double>;

// Where the four rotors are and which way they turn, in the thesis's units: rotor i sits at
// (x_i, y_i) in the body frame (x forward, y left, z up) and its drag puts a yaw torque of sign
// s_i on the body (+1: +z, a rotor turning clockwise seen from above). The virtual inputs keep
// their thesis meaning for every layout (2.41): collective thrust U1 = Kp Σ ω_i² [N], roll and
// pitch torques d U2 = Kp Σ y_i ω_i² and d U3 = −Kp Σ x_i ω_i² [N m] with d = arm_length, yaw
// torque U4 = C_D Σ s_i ω_i² [N m]; the gyroscopic sum is Ω̄ = Σ s_i ω_i (2.35).
enum class RotorFrame {
  kPlus,    // the thesis "+" (SPEC §2): rotors 1–4 at (0, −d), (d, 0), (0, d), (−d, 0)
  kX,       // PX4's quad X: front-right, rear-left, front-left, rear-right, at distance d
  kCustom,  // positions and yaw signs given
};
struct RotorLayout {
  RotorFrame frame = RotorFrame::kPlus;
  std::array<double, 4> roll{-1.0, 0.0, 1.0, 0.0};   // y_i / d
  std::array<double, 4> pitch{0.0, -1.0, 0.0, 1.0};  // −x_i / d
  std::array<double, 4> yaw{1.0, -1.0, 1.0, -1.0};   // s_i
};
// The thesis "+"; PX4's quad X with its spin directions (yaw signs −1, −1, +1, +1: rotors 1 and 2
// turn counter-clockwise); rotors at (x_i, y_i) [m] with yaw signs s_i for an arm length d [m].
RotorLayout plus_layout();
RotorLayout x_layout();
RotorLayout custom_layout(const std::array<double, 4>& x_m, const std::array<double, 4>& y_m,
                          const std::array<double, 4>& yaw_sign, double arm_length_m);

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
  RotorLayout layout;     // shared by every lane of an ensemble
  SensingParams sensing;  // the flight controller's view of it; shared by every lane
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
  f(a.motor.time_constant_up_s, b.motor.time_constant_up_s);
  f(a.motor.time_constant_down_s, b.motor.time_constant_down_s);
  f(a.motor.max_speed_rad_s, b.motor.max_speed_rad_s);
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

// Largest reachable rotor speed [rad/s]: the steady state at max_voltage, or ω_max.
inline double max_rotor_speed(const MotorParams& m) {
  if (m.model == RotorModel::kFirstOrder) return m.max_speed_rad_s;
  return steady_state_rotor_speed(m, m.max_voltage);
}

// The largest input a rotor takes: Vmax [V], or a full command (1).
inline double max_rotor_input(const MotorParams& m) {
  return m.model == RotorModel::kFirstOrder ? 1.0 : m.max_voltage;
}

}  // namespace quadtune
