// The stage every quadrotor controller shares after its control law: allocation of the virtual
// inputs U1..U4 to rotor speeds (2.41 inverted, prioritized or naive) and the rotor speed loop,
// a dynamic inversion of the rotor model (SPEC §4):
//   Vi = ( ω̇i,d + kω (ωi,d − ωi) + β0 + β1 ωi + β2 ωi² ) / b,   clamped to [0, Vmax],
// with ω̇i,d = 0 (the commanded speeds are held between controller ticks; a filtered derivative
// would anticipate the 0.091 s rotor lag but amplifies the allocation's switching). A first-order
// rotor gets the command ωi,d / ωmax, as a flight stack's mixer sends it. It uses the
// controller's nominal motor parameters, not the plant's.
#pragma once

#include <cmath>

#include "quadtune/model/allocation.hpp"
#include "quadtune/model/rotor.hpp"
#include "quadtune/model/state.hpp"

namespace quadtune {

struct RotorDriveOptions {
  AllocationMode allocation = AllocationMode::kPrioritized;
  double speed_gain_per_s = 50.0;  // kω [1/s]
  bool ideal_rotors = false;       // output commanded speeds [rad/s] instead of voltages
};

// Written for any scalar T; RotorDrive is the double instance.
template <typename T>
class RotorDriveT {
 public:
  RotorDriveT(const VehicleParams& nominal, RotorDriveOptions opt)
      : v_(nominal),
        opt_(opt),
        max_speed_(max_rotor_speed(nominal.motor)),
        factors_(nominal),
        inverse_b_(1.0 / nominal.motor.b),
        inverse_max_speed_(1.0 / max_speed_),
        thesis_drive_(nominal.layout.frame == RotorFrame::kPlus &&
                      (nominal.motor.model == RotorModel::kDcMotor || opt.ideal_rotors)) {}

  // Plant input for virtual inputs u at state x; records whether the allocation limited.
  QuadInput<T> command(const VirtualInputs<T>& u, const QuadState<T>& x) {
    // Another layout or a first-order rotor: out of line, so that the thesis "+" with its DC
    // motor, which every thesis flight takes, stays the loop below and nothing else.
    if (!thesis_drive_) [[unlikely]]
      return command_any_vehicle(u, x);
    const AllocationResult<T> a = allocate(factors_, u, max_speed_ * max_speed_, opt_.allocation);
    limited_ = a.limited;
    QuadInput<T> out;
    // The loop's constants as locals, in the primal scalar (an ensemble's broadcast once): read
    // through v_, they were read again after each store to commanded_ (which the compiler must
    // assume may alias them), and an ensemble broadcast each again, five loads and broadcasts a
    // rotor.
    using P = PrimalOf<T>;
    const P beta0(v_.motor.beta0), beta1(v_.motor.beta1), beta2(v_.motor.beta2);
    const P max_voltage(v_.motor.max_voltage), speed_gain(opt_.speed_gain_per_s);
    const P inverse_b(inverse_b_);
    const bool ideal_rotors = opt_.ideal_rotors;
    for (int i = 0; i < 4; ++i) {
      // sqrt has an infinite slope at 0: a rotor commanded to rest gets exactly 0.
      const T wd = sqrt_of_positive(a.omega_squared[i]);
      commanded_[i] = wd;
      if (ideal_rotors) {
        out[i] = wd;
        continue;
      }
      const T w = positive_part(x[idx::w1 + i]);
      const T v = (speed_gain * (wd - w) + beta0 + beta1 * w + beta2 * w * w) * inverse_b;
      // Whether it clamped is the observer's to read from the output (the accumulator's
      // saturated time), not flagged here: the flag cost the hot loop more than its one reader.
      out[i] = clamp_value(v, 0.0, max_voltage);
    }
    return out;
  }

  // The same for any layout and rotor model: the layout's inverse, then the speeds themselves
  // (ideal rotors), the voltages of the speed loop (a DC motor) or the command ωd/ωmax (a
  // first-order rotor: a flight stack's ESCs have no speed feedback).
  [[gnu::noinline]] QuadInput<T> command_any_vehicle(const VirtualInputs<T>& u,
                                                     const QuadState<T>& x) {
    const AllocationResult<T> a =
        allocate_for(factors_, u, max_speed_ * max_speed_, opt_.allocation);
    limited_ = a.limited;
    QuadInput<T> out;
    const MotorParams& m = v_.motor;
    for (int i = 0; i < 4; ++i) {
      const T wd = sqrt_of_positive(a.omega_squared[i]);
      commanded_[i] = wd;
      if (opt_.ideal_rotors) {
        out[i] = wd;
      } else if (m.model == RotorModel::kFirstOrder) {
        out[i] = clamp_value(T(wd * inverse_max_speed_), 0.0, 1.0);
      } else {
        const T w = positive_part(x[idx::w1 + i]);
        out[i] = clamp_value(
            T((opt_.speed_gain_per_s * (wd - w) + m.beta0 + m.beta1 * w + m.beta2 * w * w) *
              inverse_b_),
            0.0, m.max_voltage);
      }
    }
    return out;
  }

  // Virtual inputs the rotors deliver at state x (2.41 on the measured speeds, nominal model).
  VirtualInputs<T> delivered(const QuadState<T>& x) const {
    RotorVector<T> w;
    for (int i = 0; i < 4; ++i) w[i] = positive_part(x[idx::w1 + i]);
    return virtual_inputs(v_, w);
  }
  MaskOf<T> allocation_limited() const { return limited_; }
  const RotorVector<T>& commanded_speeds() const { return commanded_; }
  double max_speed() const { return max_speed_; }
  const RotorDriveOptions& options() const { return opt_; }

 private:
  VehicleParams v_;
  RotorDriveOptions opt_;
  double max_speed_;
  AllocationFactors factors_;
  double inverse_b_;          // 1/b [V s^2/rad] of the nominal motor: a tick multiplies
  double inverse_max_speed_;  // 1/ω_max [s/rad]
  bool thesis_drive_;         // the "+" layout with a DC motor (or ideal rotors): command's loop
  MaskOf<T> limited_{};
  RotorVector<T> commanded_ = RotorVector<T>::Zero();
};
using RotorDrive = RotorDriveT<double>;

// A law's options with the shared rotor drive in place (every quadrotor law's options have one).
template <typename Options>
Options with_drive(Options o, const RotorDriveOptions& drive) {
  o.drive = drive;
  return o;
}

}  // namespace quadtune
