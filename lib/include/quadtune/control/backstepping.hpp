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
#pragma once

#include <array>
#include <vector>

#include "quadtune/control/named_gains.hpp"
#include "quadtune/control/position_loop.hpp"
#include "quadtune/control/quadrotor_controller.hpp"
#include "quadtune/control/reference_shaper.hpp"
#include "quadtune/control/synthesis_model.hpp"

namespace quadtune {

struct BacksteppingOptions {
  double reference_bandwidth_rad_s = 2.0;         // pre-filter of steps and pulses
  double attitude_filter_bandwidth_rad_s = 20.0;  // command filter of φd, θd
  double max_tilt_deg = 35.0;                     // thrust-vector angle limit
  RotorDriveOptions drive;
};

// One (kA, kB) pair per channel, in the order roll, pitch, yaw, x, y, z.
struct BacksteppingGains {
  std::array<double, 6> ka{};
  std::array<double, 6> kb{};
  static BacksteppingGains from(const NamedGains& g);
};

SynthesisState synthesis_state(const QuadState<double>& s);

class Backstepping : public QuadrotorControllerBase {
 public:
  static NamedGains default_gains();

  Backstepping(const VehicleParams& nominal, const QuadReference& reference,
               const NamedGains& gains, BacksteppingOptions options = {});

  void reset(double t0, const QuadState<double>& x0);
  QuadInput<double> update(double t, const QuadState<double>& x, double dt);

  // The states of the loop for linearization (linear/sampled_closed_loop.hpp): the command
  // filters of φd and θd (the reference pre-filters are driven by the reference alone).
  std::vector<double> loop_state() const;
  void set_loop_state(const std::vector<double>& v);

  // The attitude and altitude laws (3.27–3.30c) on the synthesis state, given smooth attitude
  // and altitude references. U1 uses the believed mass; Ω̄ is the measured rotor-speed sum.
  VirtualInputs<double> attitude_altitude_law(const SynthesisState& X, double omega_bar,
                                              const SignalSample& phi, const SignalSample& theta,
                                              const SignalSample& psi, const SignalSample& z) const;
  // Collective thrust U1 [N] of the altitude law for the shaped altitude reference.
  double altitude_thrust(const SynthesisState& X, const SignalSample& z) const;
  // Lyapunov function V = Σ ½e² + ½z² of the roll, pitch, yaw and z channels for these refs.
  double lyapunov(const SynthesisState& X, const SignalSample& phi, const SignalSample& theta,
                  const SignalSample& psi, const SignalSample& z) const;
  // Its derivative along the synthesis model, by design −Σ (kA e² + kB z²).
  double lyapunov_rate(const SynthesisState& X, const SignalSample& phi, const SignalSample& theta,
                       const SignalSample& psi, const SignalSample& z) const;
  const SynthesisModel& model() const { return model_; }

 private:
  // Roll, pitch and yaw laws (U2, U3, U4; U1 left 0).
  VirtualInputs<double> attitude_law(const SynthesisState& X, double omega_bar,
                                     const SignalSample& phi, const SignalSample& theta,
                                     const SignalSample& psi) const;
  struct ErrorPair {
    double e, z, ka, kb;  // tracking error, second error variable and the channel's gains
  };
  std::array<ErrorPair, 4> error_pairs(const SynthesisState& X, const SignalSample& phi,
                                       const SignalSample& theta, const SignalSample& psi,
                                       const SignalSample& z) const;

  SynthesisModel model_;
  BacksteppingGains k_;
  BacksteppingOptions opt_;
  const QuadReference& ref_;
  ReferenceShaper shaper_;
  PositionLoop position_;
};

}  // namespace quadtune
