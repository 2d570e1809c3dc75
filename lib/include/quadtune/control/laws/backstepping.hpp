// Backstepping control of the full quadrotor (SPEC §4.2, thesis 3.16–3.30).
//
// Each channel (roll, pitch, yaw, x, y, z) uses the step of synthesis_model.hpp with its own
// pair of gains; the x and y channels produce commanded accelerations that become the thrust
// direction ux = m ẍcmd / U1 and, through (3.5), desired roll and pitch. Those set-points have no
// analytic derivatives, so they pass a critically damped command filter (bandwidth
// `attitude_filter_bandwidth_rad_s`) that supplies φ̇d, φ̈d — command-filtered backstepping.
// Steps and pulses of the user's reference are pre-filtered (`reference_bandwidth_rad_s`).
//
// Gains (thesis numbering): roll.k1 roll.k2, pitch.k3 pitch.k4, yaw.k5 yaw.k6, x.k7 x.k8,
// y.k9 y.k10, z.k11 z.k12; the first of each pair acts on e, the second on z.
//
// Written for any scalar T (DESIGN principle 1), like the cascade PID: with T = ceres::Jet the
// gains, or the state and the injected loop signals, carry derivatives (exact gradients of a
// mission cost; continuous-time linearization). Instances: law_instances.hpp (its GradientJet has
// 12 derivatives).
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "quadtune/control/law_entry.hpp"
#include "quadtune/control/named_gains.hpp"
#include "quadtune/control/position_loop.hpp"
#include "quadtune/control/quadrotor_controller.hpp"
#include "quadtune/control/reference_shaper.hpp"
#include "quadtune/control/synthesis_model.hpp"
#include "quadtune/model/kinematics.hpp"

namespace quadtune {

struct BacksteppingOptions {
  double reference_bandwidth_rad_s = 2.0;         // pre-filter of steps and pulses
  double attitude_filter_bandwidth_rad_s = 20.0;  // command filter of φd, θd
  double max_tilt_deg = 35.0;                     // thrust-vector angle limit
  RotorDriveOptions drive;
};

// One (kA, kB) pair per channel, in the order roll, pitch, yaw, x, y, z.
template <typename T>
struct BacksteppingGainsT {
  std::array<T, 6> ka{};
  std::array<T, 6> kb{};
  // From the 12 gains in default_gains() order (roll.k1, roll.k2, pitch.k3, ...).
  static BacksteppingGainsT from(const std::array<T, 12>& g);
};

// The synthesis state (φ, φ̇, θ, θ̇, ψ, ψ̇, x, ẋ, y, ẏ, z, ż) of a plant state: Euler rates by (2.11)
// from the attitude's trigonometry at s.
template <typename T>
SynthesisStateT<T> synthesis_state(const QuadState<T>& s, const EulerTrig<T>& trig) {
  const EulerRatesT<T> eta_dot = trig.euler_rates(s[idx::p], s[idx::q], s[idx::r]);
  return {s[idx::phi], eta_dot.phi, s[idx::theta], eta_dot.theta, s[idx::psi], eta_dot.psi,
          s[idx::x],   s[idx::vx],  s[idx::y],     s[idx::vy],    s[idx::z],   s[idx::vz]};
}

// Ω̄ = ω1 − ω2 + ω3 − ω4 (2.35), the rotor-speed sum of the gyroscopic terms.
template <typename T>
T rotor_speed_sum(const QuadState<T>& s) {
  return s[idx::w1] - s[idx::w1 + 1] + s[idx::w1 + 2] - s[idx::w1 + 3];
}

// What both backstepping laws start a tick with: the shaped references, the synthesis state
// and the measured rotor-speed sum Ω̄.
template <typename T>
struct BacksteppingTick {
  const SmoothReference& r;
  SynthesisStateT<T> X;
  T omega_bar;
};
template <typename T>
BacksteppingTick<T> backstepping_tick(ReferenceShaper& shaper, const QuadReferenceSample& ref,
                                      double dt, const QuadState<T>& s, const EulerTrig<T>& trig) {
  return {shaper.update(ref, dt), synthesis_state(s, trig), rotor_speed_sum(s)};
}

template <typename T>
class BacksteppingT : public QuadrotorLawT<BacksteppingT<T>, T> {
  friend class QuadrotorLawT<BacksteppingT<T>, T>;

 public:
  using QuadrotorLawT<BacksteppingT<T>, T>::update;
  static constexpr int kGains = 12;
  static NamedGains default_gains();

  BacksteppingT(const VehicleParams& nominal, const QuadReference& reference,
                const NamedGains& gains, BacksteppingOptions options = {})
      : BacksteppingT(nominal, reference, BacksteppingT::gains_from(gains), options) {}
  BacksteppingT(const VehicleParams& nominal, const QuadReference& reference,
                const std::array<T, kGains>& gains, BacksteppingOptions options = {});

  void reset(double t0, const QuadState<T>& x0);

  // The states of the loop for linearization: the command filters of φd and θd (the reference
  // pre-filters are driven by the reference alone), and their continuous-time derivative at
  // the last update.
  static constexpr int kContinuousStates = 4;
  std::vector<T> loop_state() const;
  void set_loop_state(const std::vector<T>& v);
  std::vector<T> loop_state_rate() const;
  static std::vector<std::string> loop_state_names() {
    return {"phi_d", "phi_d_rate", "theta_d", "theta_d_rate"};
  }

  // The attitude and altitude laws (3.27–3.30c) on the synthesis state, given smooth attitude
  // and altitude references. U1 uses the believed mass; Ω̄ is the measured rotor-speed sum.
  VirtualInputs<T> attitude_altitude_law(const SynthesisStateT<T>& X, const T& omega_bar,
                                         const SignalSampleT<T>& phi, const SignalSampleT<T>& theta,
                                         const SignalSampleT<T>& psi,
                                         const SignalSampleT<T>& z) const;
  // Collective thrust U1 [N] of the altitude law for the shaped altitude reference.
  // cos_tilt = cφ cθ at X.
  T altitude_thrust(const SynthesisStateT<T>& X, const SignalSampleT<T>& z,
                    const T& cos_tilt) const;
  // Lyapunov function V = Σ ½e² + ½z² of the roll, pitch, yaw and z channels for these refs.
  T lyapunov(const SynthesisStateT<T>& X, const SignalSampleT<T>& phi,
             const SignalSampleT<T>& theta, const SignalSampleT<T>& psi,
             const SignalSampleT<T>& z) const;
  // Its derivative along the synthesis model, by design −Σ (kA e² + kB z²).
  T lyapunov_rate(const SynthesisStateT<T>& X, const SignalSampleT<T>& phi,
                  const SignalSampleT<T>& theta, const SignalSampleT<T>& psi,
                  const SignalSampleT<T>& z) const;
  const SynthesisModel& model() const { return model_; }

 private:
  QuadInput<T> control_law(const QuadState<T>& x, double dt, const EulerTrig<T>& trig,
                           const QuadReferenceSample& r);

  // Roll, pitch and yaw laws (U2, U3, U4; U1 left 0).
  VirtualInputs<T> attitude_law(const SynthesisStateT<T>& X, const T& omega_bar,
                                const SignalSampleT<T>& phi, const SignalSampleT<T>& theta,
                                const SignalSampleT<T>& psi) const;
  struct ErrorPair {
    T e, z, ka, kb;  // tracking error, second error variable and the channel's gains
  };
  std::array<ErrorPair, 4> error_pairs(const SynthesisStateT<T>& X, const SignalSampleT<T>& phi,
                                       const SignalSampleT<T>& theta, const SignalSampleT<T>& psi,
                                       const SignalSampleT<T>& z) const;

  SynthesisModel model_;
  BacksteppingGainsT<T> k_;
  BacksteppingOptions opt_;
  const QuadReference& ref_;
  ReferenceShaper shaper_;
  PositionLoopT<T> position_;
};
using Backstepping = BacksteppingT<double>;

// Its entry in the list of laws (quadrotor_laws.hpp).
struct BacksteppingLaw
    : QuadrotorLawEntry<BacksteppingT, "backstepping", "backstepping", "aerodrome"> {
  static BacksteppingOptions options(const auto& c) { return with_drive(c.backstepping, c.drive); }
};

}  // namespace quadtune
