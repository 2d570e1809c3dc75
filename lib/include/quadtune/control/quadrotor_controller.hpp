// What every quadrotor controller exposes to the closed loop and the logs, and the rotor drive
// they share (allocation + rotor speed loop). A control law derives from this and implements
//   void reset(double t0, const QuadState<double>& x0);
//   QuadInput<double> update(double t, const QuadState<double>& x, double period_s);
#pragma once

#include "quadtune/control/rotor_drive.hpp"

namespace quadtune {

template <typename T>
class QuadrotorControllerBaseT {
 public:
  bool allocation_limited() const { return drive_.allocation_limited(); }
  const VirtualInputs<T>& virtual_inputs() const { return u_; }
  const T& desired_roll() const { return phi_d_; }     // [rad]
  const T& desired_pitch() const { return theta_d_; }  // [rad]
  const RotorDriveT<T>& drive() const { return drive_; }

 protected:
  QuadrotorControllerBaseT(const VehicleParams& nominal, const RotorDriveOptions& drive)
      : drive_(nominal, drive) {}
  // Allocates the current virtual inputs u_ and returns the plant input.
  QuadInput<T> drive_rotors(const QuadState<T>& x) { return drive_.command(u_, x); }

  RotorDriveT<T> drive_;
  VirtualInputs<T> u_;
  T phi_d_{0.0}, theta_d_{0.0};
};
using QuadrotorControllerBase = QuadrotorControllerBaseT<double>;

}  // namespace quadtune
