// What every quadrotor controller exposes to the closed loop and the logs, and the rotor drive
// they share (allocation + rotor speed loop). A control law derives from this and implements
//   void reset(double t0, const QuadState<double>& x0);
//   QuadInput<double> update(double t, const QuadState<double>& x, double period_s);
#pragma once

#include "quadtune/control/rotor_drive.hpp"

namespace quadtune {

class QuadrotorControllerBase {
 public:
  bool allocation_limited() const { return drive_.allocation_limited(); }
  const VirtualInputs<double>& virtual_inputs() const { return u_; }
  double desired_roll() const { return phi_d_; }     // [rad]
  double desired_pitch() const { return theta_d_; }  // [rad]
  const RotorDrive& drive() const { return drive_; }

 protected:
  QuadrotorControllerBase(const VehicleParams& nominal, const RotorDriveOptions& drive)
      : drive_(nominal, drive) {}
  // Allocates the current virtual inputs u_ and returns the plant input.
  QuadInput<double> drive_rotors(const QuadState<double>& x) { return drive_.command(u_, x); }

  RotorDrive drive_;
  VirtualInputs<double> u_;
  double phi_d_ = 0.0, theta_d_ = 0.0;
};

}  // namespace quadtune
