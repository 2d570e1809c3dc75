// What every quadrotor controller exposes to the closed loop and the logs, and the rotor drive
// they share (allocation + rotor speed loop). A control law derives from this and implements
//   void reset(double t0, const QuadState<double>& x0);
//   QuadInput<double> update(double t, const QuadState<double>& x, double period_s);
#pragma once

#include <array>
#include <type_traits>

#include "quadtune/control/named_gains.hpp"
#include "quadtune/control/rotor_drive.hpp"
#include "quadtune/model/kinematics.hpp"
#include "quadtune/reference/scenario.hpp"
#include "quadtune/simd/flatten.hpp"

namespace quadtune {

// Points where a loop can be broken for margins (SPEC §6): the virtual inputs U1 … U4 and the
// outer loops' thrust-direction outputs ux, uy, which every law has; and, inside a cascade
// that has them (a law with kInnerLoopPoints: px4), the body-rate set-points p, q, r and the
// velocity set-points vx, vy, vz.
enum class LoopPoint { kU1 = 0, kU2, kU3, kU4, kUx, kUy, kRateP, kRateQ, kRateR, kVx, kVy, kVz };
inline constexpr int kLoopPoints = 12;

template <typename T>
class QuadrotorControllerBaseT {
 public:
  // Breaks the loop at p: the plant side receives `injected` there, and loop_signal(p) keeps
  // what the controller computed (linear/closed_loop_model.hpp). Several points may be open.
  void break_loop(LoopPoint p, const T& injected) {
    open_ |= 1u << static_cast<int>(p);
    injected_[static_cast<int>(p)] = injected;
  }
  void close_loops() { open_ = 0; }
  const T& loop_signal(LoopPoint p) const { return signal_[static_cast<int>(p)]; }

  MaskOf<T> allocation_limited() const { return drive_.allocation_limited(); }
  const VirtualInputs<T>& virtual_inputs() const { return u_; }
  const T& desired_roll() const { return phi_d_; }     // [rad]
  const T& desired_pitch() const { return theta_d_; }  // [rad]
  const RotorDriveT<T>& drive() const { return drive_; }

 protected:
  QuadrotorControllerBaseT(const VehicleParams& nominal, const RotorDriveOptions& drive)
      : drive_(nominal, drive) {}
  // Allocates the current virtual inputs u_ and returns the plant input.
  QuadInput<T> drive_rotors(const QuadState<T>& x) { return drive_.command(u_, x); }

  // The value that goes on from point p: the controller's own, or the injection if p is open.
  T pass(LoopPoint p, const T& own) {
    const int k = static_cast<int>(p);
    if (!(open_ & (1u << k))) return own;
    signal_[k] = own;
    return injected_[k];
  }

  RotorDriveT<T> drive_;
  VirtualInputs<T> u_;
  T phi_d_{0.0}, theta_d_{0.0};
  unsigned open_ = 0;  // bit k: LoopPoint k is open
  std::array<T, kLoopPoints> injected_{}, signal_{};
};
using QuadrotorControllerBase = QuadrotorControllerBaseT<double>;

// What every quadrotor law shares beyond the base, written once: the two forms of update(), the
// gains from named ones, and the flattened form of the law. A law `Law` derives from
// QuadrotorLawT<Law, T> (CRTP) and provides, to this class as a friend, ref_ (its reference),
// kGains, default_gains() and control_law(x, dt, trig, r). A Jet flies control_law_flattened,
// the same law with every call inlined (QUADTUNE_FLATTEN: no out-of-line Eigen kernels for its
// derivative parts); a double law is left to the compiler, which inlines well on its own.
// control_law_flattened is defined in quadrotor_law_impl.hpp, which only the law's own source
// includes: it is emitted there, beside the body of control_law it inlines, by the law's
// instantiation macro (law_instances.hpp).
template <typename Law, typename T>
class QuadrotorLawT : public QuadrotorControllerBaseT<T> {
 public:
  // Plant input for state x at time t; dt is the controller period [s].
  QuadInput<T> update(double t, const QuadState<T>& x, double dt) {
    return update(t, x, dt, EulerTrig<T>(x[idx::phi], x[idx::theta]),
                  sample_references(law().ref_, t));
  }
  // The same, given the attitude's trigonometry at x (the plant's) and the references at t (the
  // flight kernel's): closed_loop.hpp.
  QuadInput<T> update(double /*t*/, const QuadState<T>& x, double dt, const EulerTrig<T>& trig,
                      const QuadReferenceSample& r) {
    if constexpr (std::is_same_v<T, double>)
      return law().control_law(x, dt, trig, r);
    else
      return control_law_flattened(x, dt, trig, r);
  }

 protected:
  QuadrotorLawT(const VehicleParams& nominal, const RotorDriveOptions& drive)
      : QuadrotorControllerBaseT<T>(nominal, drive) {}

  // Named gains as the law's gain array (default_gains() order), for its NamedGains constructor.
  static auto gains_from(const NamedGains& g) {
    return named_gain_array<T, Law::kGains>(g, Law::default_gains());
  }

 private:
  QUADTUNE_FLATTEN QuadInput<T> control_law_flattened(const QuadState<T>& x, double dt,
                                                      const EulerTrig<T>& trig,
                                                      const QuadReferenceSample& r);
  Law& law() { return static_cast<Law&>(*this); }
};

}  // namespace quadtune
