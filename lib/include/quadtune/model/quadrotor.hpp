// The full nonlinear quadrotor model of SPEC §2 (thesis 2.35–2.41), written once for any scalar.
//
//   QuadrotorPlant plant{thesis_vehicle()};
//   QuadState<double> xdot = plant.derivative(t, x, voltages);
//
// The plant owns its true parameters; a scenario may perturb them (mass profile, Ix != Iy, drag)
// while a controller keeps its nominal VehicleParams (DESIGN principle 3).
#pragma once

#include <array>
#include <cstdint>
#include <type_traits>

#include "quadtune/model/kinematics.hpp"
#include "quadtune/model/mass_profile.hpp"
#include "quadtune/model/rotor.hpp"
#include "quadtune/model/state.hpp"
#include "quadtune/model/vehicle.hpp"
#include "quadtune/scalar.hpp"
#include "quadtune/simd/state_store.hpp"

namespace quadtune {

// ω_i² of the four rotors: one vector product for a double or lanes (2 SSE multiplies), four
// Jets built in place for a Jet (a vector of Jets first builds each as zero, then copies).
template <typename T>
auto rotor_speed_squares(const RotorVector<T>& omega) {
  if constexpr (kIsJet<T>)
    return std::array<T, 4>{omega[0] * omega[0], omega[1] * omega[1], omega[2] * omega[2],
                            omega[3] * omega[3]};
  else
    return RotorVector<T>(omega.cwiseProduct(omega));
}

// The rotors' roll, pitch and yaw sums U2, U3, U4 and the gyroscopic sum Ω̄ of a layout other
// than the thesis "+" (RotorLayout): d U2 = Σ y_i F_i, d U3 = −Σ x_i F_i, U4 = Σ s_i C_D ω_i²,
// Ω̄ = Σ s_i ω_i.
template <typename T>
struct RotorSumsT {
  T U2, U3, U4, omega_bar;
};
template <typename T, typename P, typename W2>
[[gnu::noinline]] RotorSumsT<T> layout_rotor_sums(const RotorLayout& a, const P& kp, const P& cd,
                                                  const W2& w2, const RotorVector<T>& omega) {
  const auto sum = [](const std::array<double, 4>& w, const auto& x) {
    return w[0] * x[0] + w[1] * x[1] + w[2] * x[2] + w[3] * x[3];
  };
  return {T(kp * sum(a.roll, w2)), T(kp * sum(a.pitch, w2)), T(cd * sum(a.yaw, w2)),
          T(sum(a.yaw, omega))};
}

// What the rigid body's equations (2.39, 2.40) divide by, as reciprocals: 1/m [1/kg] and 1/Ix,
// 1/Iy, 1/Iz [1/(kg m^2)]. A division takes several multiplications' time and each stage's
// chain waits on it: multiplying by reciprocals taken once (the inertias' once a step,
// QuadrotorPlantT::hold) made a stage's eight divisions one.
template <typename P>
struct BodyReciprocalsT {
  P mass, Ix, Iy, Iz;
};

// State derivative of the rigid body plus rotors for rotor speeds `omega` [rad/s]; `inverse`
// holds the reciprocals of the mass [kg] and inertias.
// Rows 0–11; the rotor-speed rows 12–15 are the caller's to write (rotor model or ideal rotors).
// P is the parameters' scalar: double (for a double or Jet state), or an ensemble's lanes.
// `trig` is the attitude's trigonometry at s (QuadrotorPlantT::attitude_trig).
template <typename T, typename P>
QuadState<T> rigid_body_derivative(const VehicleParamsT<P>& v, const BodyReciprocalsT<P>& inverse,
                                   const QuadState<T>& s, const RotorVector<T>& omega,
                                   const EulerTrig<T>& trig) {
  // References and named scalars rather than Eigen vectors of T: a Jet copy or a Jet built as
  // zero and then assigned writes all its derivative parts (the gradient's RK4 spent a third of
  // its instructions on them).
  const T &p = s[idx::p], &q = s[idx::q], &r = s[idx::r];
  // Parameters stay double: a Jet times a double costs half a Jet times a Jet, and a double
  // run computes exactly the same expressions.
  const P kp = v.lift_coefficient, cd = v.drag_coefficient;
  const auto w2 = rotor_speed_squares(omega);
  const T U1 = kp * (w2[0] + w2[1] + w2[2] + w2[3]);  // (2.41)
  // The thesis "+" (2.41) inline; any other layout out of line (RotorSumsT): a branch, where
  // selecting between the two would compute both on every stage.
  const RotorSumsT<T> sums = v.layout.frame == RotorFrame::kPlus
                                 ? RotorSumsT<T>{T(kp * (w2[2] - w2[0])), T(kp * (w2[3] - w2[1])),
                                                 T(cd * (w2[0] - w2[1] + w2[2] - w2[3])),
                                                 T(omega[0] - omega[1] + omega[2] - omega[3])}
                                 // (2.35)
                                 : layout_rotor_sums<T>(v.layout, kp, cd, w2, omega);
  const T &U2 = sums.U2, &U3 = sums.U3, &U4 = sums.U4, &omega_bar = sums.omega_bar;

  QuadState<T> ds;
  ds[idx::x] = s[idx::vx];
  ds[idx::y] = s[idx::vy];
  ds[idx::z] = s[idx::vz];
  const ThrustDirectionT<T> n = trig.thrust_direction();
  ds[idx::vx] = (-v.Kfdx * s[idx::vx] + n.x * U1) * inverse.mass;             // (2.39a)
  ds[idx::vy] = (-v.Kfdy * s[idx::vy] + n.y * U1) * inverse.mass;             // (2.39b)
  ds[idx::vz] = (-v.Kfdz * s[idx::vz] + n.z * U1) * inverse.mass - kGravity;  // (2.39c)
  const EulerRatesT<T> eta_dot = trig.euler_rates(p, q, r);                   // (2.11)
  ds[idx::phi] = eta_dot.phi;
  ds[idx::theta] = eta_dot.theta;
  ds[idx::psi] = eta_dot.psi;
  const P d = v.arm_length, jr = v.rotor_inertia;
  // (2.40) with the arm length d and sign-correct friction p|p| (SPEC §2).
  ds[idx::p] = ((v.Iy - v.Iz) * q * r - v.Kfax * signed_square(p) - jr * omega_bar * q + d * U2) *
               inverse.Ix;
  ds[idx::q] = ((v.Iz - v.Ix) * p * r - v.Kfay * signed_square(q) + jr * omega_bar * p + d * U3) *
               inverse.Iy;
  ds[idx::r] = ((v.Ix - v.Iy) * p * q - v.Kfaz * signed_square(r) + U4) * inverse.Iz;
  return ds;
}

// The same, taking the trigonometry first: few values are live across its calls (a vector call
// of an ensemble, or sincos, clobbers every SIMD register).
template <typename T, typename P>
QuadState<T> rigid_body_derivative(const VehicleParamsT<P>& v, const BodyReciprocalsT<P>& inverse,
                                   const QuadState<T>& s, const RotorVector<T>& omega) {
  return rigid_body_derivative(v, inverse, s, omega,
                               EulerTrig<T>(s[idx::phi], s[idx::theta], s[idx::psi]));
}

// The mass profile a plant of parameter scalar P carries: one, or one per lane (plant_lanes.hpp).
template <typename P>
struct MassProfileOf {
  using type = MassProfile;
};

// P = double is the plant (QuadrotorPlant); P = Lanes<K> is K plants flown in lockstep
// (plant_lanes.hpp packs them).
template <typename P>
struct QuadrotorPlantT {
  VehicleParamsT<P> params;  // the plant's true parameters (params.mass is ignored: see mass)
  typename MassProfileOf<P>::type mass{};  // a constant 0.486 kg unless set
  // Ideal rotors: the input is the commanded rotor speed [rad/s] and ω follows it at once
  // (12-state rigid body); for analysis only, never the default.
  bool ideal_rotors = false;
  // Fraction of the commanded voltage each motor turns into torque (1 = healthy); a weakened
  // motor of robust tuning has less (e.g. 0.8). Not applied with ideal rotors.
  std::array<P, 4> motor_efficiency{1.0, 1.0, 1.0, 1.0};
  // Which noise this plant's flights see (with params.sensing.noise_seed): robust tuning gives
  // each sampled plant its own.
  std::uint64_t noise_stream = 0;

  static constexpr int kStates = kStateSize;
  static constexpr int kInputs = kInputSize;

  static QuadrotorPlantT nominal(const VehicleParams& v) {
    QuadrotorPlantT p;
    p.params = v;
    p.mass = MassProfile::constant(v.mass);
    return p;
  }

  // The sines and cosines of roll, pitch and yaw at s: what every derivative evaluation at s
  // computes first, and what a controller tick at s needs too (closed_loop.hpp shares them).
  template <typename T>
  static EulerTrig<T> attitude_trig(const QuadState<T>& s) {
    return EulerTrig<T>(s[idx::phi], s[idx::theta], s[idx::psi]);
  }

  // The attitude's trigonometry at an integrator stage x + h k, from `at_x`, that of x: its
  // angles lie h η̇ from x's, a small step (EulerTrig's stepping constructor).
  template <typename T>
  static EulerTrig<T> stage_trig(const EulerTrig<T>& at_x, const QuadState<T>& stage,
                                 const QuadState<T>& k, double h) {
    return EulerTrig<T>(at_x, stage[idx::phi], stage[idx::theta], stage[idx::psi],
                        T(h * k[idx::phi]), T(h * k[idx::theta]), T(h * k[idx::psi]));
  }

  // What the rotors make of input u while it is held (zero-order hold): the driver's clamp to
  // [0, Vmax], the motor efficiency and b V − β0 of (2.37), the same for every stage of an
  // integrator step, so the integrators take them once a step (sim/held_input.hpp: RK4 and the
  // Dormand–Prince oracle) rather than once a stage.
  template <typename T>
  struct HeldInput {
    QuadInput<T> u;  // as commanded (ideal rotors: the rotor speeds [rad/s])
    // b η clamp(V, 0, Vmax) − β0 per rotor [rad/s^2]; for a first-order rotor the commanded
    // speed η clamp(u, 0, 1) ω_max [rad/s].
    RotorVector<T> drive = RotorVector<T>::Zero();
    // 1/Ix, 1/Iy, 1/Iz [1/(kg m^2)]: the plant's, taken once a step (BodyReciprocalsT).
    std::array<P, 3> inverse_inertia{P(1.0), P(1.0), P(1.0)};
  };
  template <typename T>
  HeldInput<T> hold(const QuadInput<T>& u) const {
    HeldInput<T> h{u};
    h.inverse_inertia = {P(1.0) / params.Ix, P(1.0) / params.Iy, P(1.0) / params.Iz};
    if (ideal_rotors) return h;
    if (params.motor.model == RotorModel::kFirstOrder) [[unlikely]] {
      for (int i = 0; i < 4; ++i)
        h.drive[i] =
            T(motor_efficiency[i] * clamp_value(u[i], 0.0, 1.0)) * params.motor.max_speed_rad_s;
      return h;
    }
    // The motor driver cannot apply more than [0, Vmax] whatever it is asked (SPEC §2).
    for (int i = 0; i < 4; ++i)
      h.drive[i] = rotor_drive_term(
          params.motor, T(motor_efficiency[i] * clamp_value(u[i], 0.0, params.motor.max_voltage)));
    return h;
  }

  // dx/dt at time t [s] for input u (voltages [V], or rotor speeds [rad/s] with ideal rotors);
  // `trig`: the attitude's trigonometry at s (attitude_trig) if the caller has it.
  template <typename T, typename... Trig>
  QuadState<T> derivative(double t, const QuadState<T>& s, const QuadInput<T>& u,
                          const Trig&... trig) const {
    return derivative(t, s, hold(u), trig...);
  }
  // The same for a held input (hold(u)).
  template <typename T, typename... Trig>
  QuadState<T> derivative(double t, const QuadState<T>& s, const HeldInput<T>& held,
                          const Trig&... trig) const {
    static_assert(sizeof...(Trig) <= 1);
    // One named result for every path, so that it is built in the caller's state (NRVO): with a
    // second return of another object, the compiler built it aside and copied it out, and the
    // copy's wide load of rows 8–15 could not be forwarded from the narrower stores that had just
    // written them.
    RotorVector<T> omega;
    if (ideal_rotors) {
      omega = held.u;  // the commanded rotor speeds, taken at once
    } else if constexpr (std::is_same_v<T, double>) {
      // The rotor speeds, floored at 0: select(ω < 0, 0, ω), which is std::max(ω, 0).
      // One vector max for a double (Eigen's cwiseMax is std::max lane by lane, NaN and −0
      // included), stored whole: four scalar stores that the derivative then reads back as one
      // vector cannot be forwarded from the store buffer, which stalled every stage natively.
      omega = s.template tail<4>().cwiseMax(0.0);
    } else {
      for (int i = 0; i < 4; ++i) {
        omega[i] = s[idx::w1 + i];
        zero_where(omega[i], primal(omega[i]) < 0.0);
      }
    }
    const BodyReciprocalsT<P> inverse{P(1.0) / P(mass.at(t)), held.inverse_inertia[0],
                                      held.inverse_inertia[1], held.inverse_inertia[2]};
    QuadState<T> ds = rigid_body_derivative<T>(params, inverse, s, omega, trig...);
    if (ideal_rotors) {  // ideal rotors have no dynamics: their rows are 0
      for (int i = 0; i < 4; ++i) ds[idx::w1 + i] = T(0.0);
    } else if (params.motor.model == RotorModel::kFirstOrder) [[unlikely]] {
      const P up = P(1.0) / params.motor.time_constant_up_s;
      const P down = P(1.0) / params.motor.time_constant_down_s;
      for (int i = 0; i < 4; ++i)
        ds[idx::w1 + i] = first_order_rotor_acceleration(omega[i], held.drive[i], up, down);
    } else {
      for (int i = 0; i < 4; ++i)
        ds[idx::w1 + i] = rotor_acceleration_from_drive(params.motor, omega[i], held.drive[i]);
    }
    if constexpr (std::is_same_v<T, double>) simd::store_upper_rows_whole(ds);
    return ds;
  }

  // With ideal rotors the rotor-speed states take the commanded speeds when the input changes.
  template <typename T>
  void apply_input(QuadState<T>& s, const QuadInput<T>& u) const {
    if (ideal_rotors) s.template tail<4>() = u;
  }
};
using QuadrotorPlant = QuadrotorPlantT<double>;

}  // namespace quadtune
