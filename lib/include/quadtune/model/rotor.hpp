// Rotor (brushless motor + propeller) dynamics. The thesis DC motor, SPEC §2 / (2.37):
//   dω/dt = b V − β0 − β1 ω − β2 ω²,   ω >= 0;
// at ω = 0 a voltage below β0/b leaves the rotor at rest (friction holds it). The first-order
// model (RotorModel::kFirstOrder, the Gazebo motor model):
//   dω/dt = (ω_cmd − ω)/τ,   ω_cmd = u ω_max,   τ = τ_up if ω_cmd > ω, else τ_down.
#pragma once

#include "quadtune/model/vehicle.hpp"
#include "quadtune/scalar.hpp"

namespace quadtune {

// The part of (2.37) the voltage sets, b V − β0 [rad/s^2]: constant while the input is held, so an
// integrator step computes it once for all its stages (QuadrotorPlantT::hold).
template <typename T, typename P>
T rotor_drive_term(const MotorParamsT<P>& m, const T& voltage) {
  return m.b * voltage - m.beta0;
}

// Rotor acceleration [rad/s^2] at speed omega [rad/s] given drive = b V − β0 (rotor_drive_term):
// the same operations in the same order as the expression in full, so the same bits.
template <typename T, typename P>
T rotor_acceleration_from_drive(const MotorParamsT<P>& m, const T& omega, const T& drive) {
  T acc = drive - m.beta1 * omega - m.beta2 * omega * omega;
  zero_where(acc, primal(omega) <= 0.0 && primal(acc) < 0.0);  // cannot spin backwards
  return acc;
}

// Rotor acceleration [rad/s^2] at speed omega [rad/s] and voltage [V]. The voltage is taken as
// given (the caller clamps it to [0, Vmax]).
template <typename T, typename P>
T rotor_acceleration(const MotorParamsT<P>& m, const T& omega, const T& voltage) {
  return rotor_acceleration_from_drive(m, omega, T(rotor_drive_term(m, voltage)));
}

// First-order rotor acceleration [rad/s^2] at speed omega toward the commanded speed
// omega_cmd [rad/s]; inverse_up and inverse_down are 1/τ_up and 1/τ_down [1/s].
template <typename T, typename P>
T first_order_rotor_acceleration(const T& omega, const T& omega_cmd, const P& inverse_up,
                                 const P& inverse_down) {
  const T gap = omega_cmd - omega;
  // Rising within a nanoradian per second of the command: at a trim, where the command is the
  // speed up to rounding, the linear model takes τ_up whichever way the rounding went.
  return gap * select(primal(gap) > -1e-9, T(inverse_up), T(inverse_down));
}

// Input that holds the rotor at speed omega, unclamped: the voltage of the steady state of
// (2.37) [V], or the command ω/ω_max of the first-order model.
template <typename T>
T holding_voltage(const MotorParams& m, const T& omega) {
  if (m.model == RotorModel::kFirstOrder) return omega / T(m.max_speed_rad_s);
  return (T(m.beta0) + T(m.beta1) * omega + T(m.beta2) * omega * omega) / T(m.b);
}

// Small-signal time constant [s] of the rotor about speed omega: 1/(β1 + 2 β2 ω), or τ_up of the
// first-order model (the linear model about a trim takes the rising branch).
inline double rotor_time_constant(const MotorParams& m, double omega) {
  if (m.model == RotorModel::kFirstOrder) return m.time_constant_up_s;
  return 1.0 / (m.beta1 + 2.0 * m.beta2 * omega);
}

}  // namespace quadtune
