// Adaptive backstepping for roll, pitch, yaw and altitude (SPEC §4.3, thesis 4.11–4.36):
// certainty-equivalence backstepping whose unknown physical parameters are estimated by Lyapunov
// adaptation laws, so the vehicle keeps tracking with asymmetric inertia, unknown drag and a mass
// that changes in flight. x and y use the non-adaptive backstepping step (thesis ch. 4 adapts
// only attitude and altitude) with the same command filter as backstepping.hpp.
//
// Roll (4.21, 4.29), with h1 = 1/b1 = Ix/d and λ = (a1, a2, a3)/b1:
//   z1 = φ − φd,  z2 = φ̇ + c1 z1 − φ̇d,  Y = φ̈d − c1 (z2 − c1 z1),  W = (θ̇ψ̇, φ̇|φ̇|, Ω̄θ̇)
//   U2 = −z1 − c2 z2 − λ̂·W + ĥ1 Y,     λ̂̇ = γφ z2 W,   ĥ̇1 = −γφ z2 Y
// Pitch and yaw alike (yaw has no gyroscopic term). Altitude (4.31c, 4.32c), λ11 = −Kfdz:
//   U1 = (−λ̂11 ż − c12 z12 − z11 + m̂ Yz) / (cφ cθ),  λ̂̇11 = γz z12 ż,  m̂̇ = −γz z12 Yz.
// The estimates start from the controller's nominal vehicle and are integrated at the controller
// period (forward Euler); a box projection keeps each one physical (m̂, ĥ > 0, frictions >= 0).
// The adaptation is driven by *compensated* tracking errors z̄ = z − ξ (command-filtered
// backstepping, Farrell, Polycarpou, Sharma & Dong, IEEE TAC 2009): ξ follows the error dynamics
// driven by δ = (input the rotors delivered) − (input the law asked for), so the part of the
// error caused by rotor lag and saturation does not bias the estimates. Without it the 0.02 s
// rotor speed loop reads as extra inertia and Iz drifts to its bound. Adaptation also pauses
// beyond 20° of roll or pitch, where the small-angle synthesis model (3.1) no longer holds.
//
// Gains: roll.c1 roll.c2 pitch.c3 pitch.c4 yaw.c5 yaw.c6 x.c7 x.c8 y.c9 y.c10 z.c11 z.c12,
// gamma.phi gamma.theta gamma.psi gamma.z.
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "quadtune/control/laws/backstepping.hpp"
#include "quadtune/model/kinematics.hpp"
#include "quadtune/model/quadrotor.hpp"

namespace quadtune {

// Written for any scalar T like the other laws (estimates, compensators and gains in T).
// Instances: law_instances.hpp (its GradientJet has 16 derivatives).
template <typename T>
class AdaptiveBacksteppingT : public QuadrotorLawT<AdaptiveBacksteppingT<T>, T> {
  friend class QuadrotorLawT<AdaptiveBacksteppingT<T>, T>;

 public:
  using QuadrotorLawT<AdaptiveBacksteppingT<T>, T>::update;
  static constexpr int kEstimates = 13;
  static constexpr int kGains = 16;
  static NamedGains default_gains();

  AdaptiveBacksteppingT(const VehicleParams& nominal, const QuadReference& reference,
                        const NamedGains& gains, BacksteppingOptions options = {})
      : AdaptiveBacksteppingT(nominal, reference, AdaptiveBacksteppingT::gains_from(gains),
                              options) {}
  AdaptiveBacksteppingT(const VehicleParams& nominal, const QuadReference& reference,
                        const std::array<T, kGains>& gains, BacksteppingOptions options = {});

  void reset(double t0, const QuadState<T>& x0);

  // The states of the loop for linearization: the φd, θd command filters, the compensators ξ
  // and the law's previous output (the estimates are parameters there, frozen with γ = 0).
  // The first 12 are the continuous-time model's states: there the compensators are driven by
  // δ = delivered − asked at the same instant, and the previous output is a sampled-data state
  // only. loop_state_rate(): their derivatives at the last update.
  static constexpr int kContinuousStates = 12;
  std::vector<T> loop_state() const;
  void set_loop_state(const std::vector<T>& v);
  std::vector<T> loop_state_rate() const;
  static std::vector<std::string> loop_state_names() {
    return {"phi_d",     "phi_d_rate", "theta_d", "theta_d_rate", "xi1_roll", "xi2_roll",
            "xi1_pitch", "xi2_pitch",  "xi1_yaw", "xi2_yaw",      "xi1_z",    "xi2_z",
            "U1_prev",   "U2_prev",    "U3_prev", "U4_prev"};
  }

  // Estimates in physical units: Ix, Iy−Iz, Kfax, Jr (roll), Iy, Iz−Ix, Kfay, Jr (pitch), Iz,
  // Ix−Iy, Kfaz, Kfdz, mass; of lane `lane` for an ensemble.
  const std::vector<std::string>& estimate_names() const;
  std::array<double, kEstimates> estimate_values(int lane = 0) const;
  // The plant's values of the same quantities (mass at t_end).
  std::array<double, kEstimates> true_estimates(const QuadrotorPlant& plant, double t_end) const;

 private:
  QuadInput<T> control_law(const QuadState<T>& x, double dt, const EulerTrig<T>& trig,
                           const QuadReferenceSample& r);

  // Parameter vector θ of one attitude channel: h and λ1..λ3 (yaw uses λ1, λ2).
  struct Channel {
    T h = T(0.0);
    std::array<T, 3> lambda{};
  };
  // The compensating signals ξ1, ξ2 of one channel: ξ̇1 = −c1 ξ1 + ξ2, h ξ̇2 = −ξ1 − c2 ξ2 + δ.
  struct Compensator {
    T xi1 = T(0.0), xi2 = T(0.0);
    std::array<T, 2> rate(const T& c1, const T& c2, const T& h, const T& delta) const {
      return {-c1 * xi1 + xi2, (-xi1 - c2 * xi2 + delta) / h};
    }
    void step(const T& c1, const T& c2, const T& h, const T& delta, double dt) {
      const std::array<T, 2> d = rate(c1, c2, h, delta);
      xi1 += dt * d[0];
      xi2 += dt * d[1];
    }
  };
  // Control of one attitude channel; its adaptation step goes to `step` (applied later).
  T attitude_channel(const Channel& ch, const T& c_e, const T& c_z, const T& gamma, const T& e,
                     const T& e_rate, const SignalSampleT<T>& ref, const std::array<T, 3>& W,
                     const T& xi2, double dt, Channel& step) const;
  // The projected estimates after `step` where `adapting` holds (per lane for an ensemble).
  void apply(Channel& ch, const Channel& step, int bounds_offset, const MaskOf<T>& adapting);

  VehicleParams nominal_;
  SynthesisModel model_;
  std::array<T, 12> c_{};
  std::array<T, 4> gamma_{};  // φ, θ, ψ, z
  BacksteppingOptions opt_;
  const QuadReference& ref_;
  ReferenceShaper shaper_;
  PositionLoopT<T> position_;
  Channel roll_{}, pitch_{}, yaw_{};
  T lambda11_ = T(0.0), mass_ = T(0.0);  // −Kfdz and m estimates
  std::array<Compensator, 4> comp_{};    // roll, pitch, yaw, altitude
  VirtualInputs<T> last_law_{};          // what the law asked for at the previous tick
  bool have_last_ = false;
  std::array<T, 4> delta_now_{};  // δ of U1 (tilt-scaled), U2, U3, U4 at the last update
  std::array<double, 15> lower_{}, upper_{};  // projection boxes of the raw estimates
};
using AdaptiveBackstepping = AdaptiveBacksteppingT<double>;

// Its entry in the list of laws (quadrotor_laws.hpp). Linearized with the estimates frozen:
// the adaptation gains set to 0.
struct AdaptiveBacksteppingLaw : QuadrotorLawEntry<AdaptiveBacksteppingT, "adaptive",
                                                   "adaptive-backstepping", "adaptive-yaw"> {
  static BacksteppingOptions options(const auto& c) { return with_drive(c.backstepping, c.drive); }
  static constexpr std::array<std::string_view, 4> kAdaptationGains{"gamma.phi", "gamma.theta",
                                                                    "gamma.psi", "gamma.z"};
};

}  // namespace quadtune
