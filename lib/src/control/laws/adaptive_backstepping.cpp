#include "quadtune/control/laws/adaptive_backstepping.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "quadtune/control/law_instances.hpp"
#include "quadtune/model/kinematics.hpp"
#include "quadtune/simd/lane_math.hpp"

namespace quadtune {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
// The synthesis model (3.1) is a small-angle model: beyond this roll or pitch the regressors no
// longer describe the plant and adaptation pauses.
constexpr double kSmallAngleRad = 20.0 * kDegToRad;
constexpr const char* kChannels[6] = {"roll", "pitch", "yaw", "x", "y", "z"};

std::string design_gain(int channel, int which) {
  return std::string(kChannels[channel]) + ".c" + std::to_string(2 * channel + 1 + which);
}

// Box projection: an estimate never leaves [lo, hi].
template <typename T>
T project(const T& v, double lo, double hi) {
  return clamp_value(v, lo, hi);
}

}  // namespace

template <typename T>
NamedGains AdaptiveBacksteppingT<T>::default_gains() {
  // Closed-loop error dynamics of an attitude channel: s² + (c1 + c2/h) s + (c1 c2 + 1)/h with
  // h = Ix/d = 0.0153 (roll, pitch) or Iz = 0.00766 (yaw). c1 = 5, c2 = 0.15 give ωn ≈ 10.7 rad/s,
  // ζ ≈ 0.69; yaw c5 = 2, c6 = 0.1 give ωn ≈ 12.5, ζ ≈ 0.6; altitude (h = m) c11 = 1, c12 = 2
  // give ωn ≈ 2.5, ζ ≈ 1. x and y as in backstepping (kA = kB = 1).
  const double c[12] = {5.0, 0.15, 5.0, 0.15, 2.0, 0.1, 1.0, 1.0, 1.0, 1.0, 1.0, 2.0};
  std::vector<GainSpec> specs;
  for (int ch = 0; ch < 6; ++ch)
    for (int w = 0; w < 2; ++w)
      specs.push_back({design_gain(ch, w), c[2 * ch + w], 1e-4, 50.0, ""});
  // Adaptation gains. Their scale follows from the regressors: in yaw the friction regressor
  // ψ̇|ψ̇| is about 0.15 rad²/s² on adaptive-yaw, so γψ = 100 gives the Kfaz estimate a time
  // constant of a few seconds; roll and pitch see large regressors on every manoeuvre and take
  // γ = 1e-4; altitude (Yz ≈ g) takes 0.05, m̂ settling in about 10 s.
  specs.push_back({"gamma.phi", 1e-4, 0.0, 1.0, ""});
  specs.push_back({"gamma.theta", 1e-4, 0.0, 1.0, ""});
  specs.push_back({"gamma.psi", 100.0, 0.0, 1e4, ""});
  specs.push_back({"gamma.z", 0.05, 0.0, 10.0, ""});
  return NamedGains(std::move(specs));
}

// gains: the 12 design gains c1 … c12 (channel order roll, pitch, yaw, x, y, z), then γφ, γθ,
// γψ, γz — default_gains() order.
template <typename T>
AdaptiveBacksteppingT<T>::AdaptiveBacksteppingT(const VehicleParams& nominal,
                                                const QuadReference& reference,
                                                const std::array<T, kGains>& gains,
                                                BacksteppingOptions options)
    : QuadrotorLawT<AdaptiveBacksteppingT<T>, T>(nominal, options.drive),
      nominal_(nominal),
      model_(SynthesisModel::from(nominal)),
      opt_(options),
      ref_(reference),
      shaper_(reference, options.reference_bandwidth_rad_s),
      position_(gains[6], gains[7], gains[8], gains[9], options.attitude_filter_bandwidth_rad_s,
                options.max_tilt_deg * kDegToRad) {
  for (int k = 0; k < 12; ++k) c_[k] = gains[k];
  gamma_ = {gains[12], gains[13], gains[14], gains[15]};
}

template <typename T>
void AdaptiveBacksteppingT<T>::reset(double t0, const QuadState<T>&) {
  shaper_.reset(t0);
  position_.reset();
  const SynthesisModel& m = model_;
  // Start from the nominal model (the thesis's "table values").
  roll_ = {T(1.0 / m.b1), {T(m.a1 / m.b1), T(m.a2 / m.b1), T(m.a3 / m.b1)}};
  pitch_ = {T(1.0 / m.b2), {T(m.a4 / m.b2), T(m.a5 / m.b2), T(m.a6 / m.b2)}};
  yaw_ = {T(1.0 / m.b3), {T(m.a7 / m.b3), T(m.a8 / m.b3), T(0.0)}};
  lambda11_ = T(-nominal_.Kfdz);
  mass_ = T(nominal_.mass);
  comp_ = {};
  have_last_ = false;
  // Projection boxes: h and m within [0.2, 5] x nominal; inertia differences within ±5 h;
  // friction and rotor-inertia terms keep their physical sign, up to 100x nominal. From the
  // nominal model's doubles (the starting estimates above), the same in every lane.
  auto set_channel = [&](int off, double h, double lambda2, double lambda3, int sign_l2,
                         int sign_l3) {
    lower_[off] = 0.2 * h;
    upper_[off] = 5.0 * h;
    lower_[off + 1] = -5.0 * h;
    upper_[off + 1] = 5.0 * h;
    const double l2 = std::max(std::abs(lambda2), 1e-6) * 100.0;
    const double l3 = std::max(std::abs(lambda3), 1e-6) * 100.0;
    lower_[off + 2] = sign_l2 < 0 ? -l2 : 0.0;
    upper_[off + 2] = sign_l2 < 0 ? 0.0 : l2;
    lower_[off + 3] = sign_l3 < 0 ? -l3 : (sign_l3 > 0 ? 0.0 : -l3);
    upper_[off + 3] = sign_l3 < 0 ? 0.0 : l3;
  };
  set_channel(0, 1.0 / m.b1, m.a2 / m.b1, m.a3 / m.b1, -1, -1);  // λ2 = −Kfax/d, λ3 = −Jr/d <= 0
  set_channel(4, 1.0 / m.b2, m.a5 / m.b2, m.a6 / m.b2, -1, +1);  // λ2 = −Kfay/d <= 0, λ3 = +Jr/d
  set_channel(8, 1.0 / m.b3, m.a8 / m.b3, 0.0, -1, +1);  // λ2 = −Kfaz <= 0; λ3 unused (stays 0)
  lower_[12] = -100.0 * std::max(nominal_.Kfdz, 1e-6);
  upper_[12] = 0.0;
  lower_[13] = 0.2 * nominal_.mass;
  upper_[13] = 5.0 * nominal_.mass;
}

template <typename T>
T AdaptiveBacksteppingT<T>::attitude_channel(const Channel& ch, const T& c_e, const T& c_z,
                                             const T& gamma, const T& e, const T& e_rate,
                                             const SignalSampleT<T>& ref, const std::array<T, 3>& W,
                                             const T& xi2, double dt, Channel& step) const {
  const T z1 = e;                                 // angle error
  const T z2 = e_rate + c_e * z1;                 // x2 + c1 z1 − φ̇d
  const T Y = ref.accel - c_e * (z2 - c_e * z1);  // φ̈d − c1 (z2 − c1 z1)
  const T u = -z1 - c_z * z2 - (ch.lambda[0] * W[0] + ch.lambda[1] * W[1] + ch.lambda[2] * W[2]) +
              ch.h * Y;  // (4.21), sgn(h) = +1
  // Adaptation (4.29) on the compensated error z̄2 = z2 − ξ2, one forward-Euler step.
  const T z2c = z2 - xi2;
  for (int i = 0; i < 3; ++i) step.lambda[i] = dt * gamma * z2c * W[i];
  step.h = -dt * gamma * z2c * Y;
  return u;
}

template <typename T>
void AdaptiveBacksteppingT<T>::apply(Channel& ch, const Channel& step, int off,
                                     const MaskOf<T>& adapting) {
  for (int i = 0; i < 3; ++i)
    ch.lambda[i] = select(
        adapting, project(ch.lambda[i] + step.lambda[i], lower_[off + 1 + i], upper_[off + 1 + i]),
        ch.lambda[i]);
  ch.h = select(adapting, project(ch.h + step.h, lower_[off], upper_[off]), ch.h);
}

template <typename T>
QuadInput<T> AdaptiveBacksteppingT<T>::control_law(const QuadState<T>& s, double dt,
                                                   const EulerTrig<T>& trig,
                                                   const QuadReferenceSample& ref) {
  const auto [r, X, omega_bar] = backstepping_tick(shaper_, ref, dt, s, trig);
  const T c = trig.cphi * trig.cth;
  const T tilt = select(c < T(0.1), T(0.1), c);  // floor: no blow-up
  if (have_last_) {
    // δ over the last period: delivered (measured rotor speeds) minus asked.
    const VirtualInputs<T> got = this->drive_.delivered(s);
    comp_[0].step(c_[0], c_[1], roll_.h, got.U2 - last_law_.U2, dt);
    comp_[1].step(c_[2], c_[3], pitch_.h, got.U3 - last_law_.U3, dt);
    comp_[2].step(c_[4], c_[5], yaw_.h, got.U4 - last_law_.U4, dt);
    comp_[3].step(c_[10], c_[11], mass_, tilt * (got.U1 - last_law_.U1), dt);
  }
  VirtualInputs<T>& u = this->u_;
  // Altitude (4.31c, 4.32c).
  const T z11 = X[10] - r.z.value;
  const T z12 = X[11] + c_[10] * z11 - r.z.rate;
  const T Yz = r.z.accel + kGravity - c_[10] * (z12 - c_[10] * z11);
  u.U1 = (-lambda11_ * X[11] - c_[11] * z12 - z11 + mass_ * Yz) / tilt;
  // x and y: non-adaptive backstepping, with the estimated mass.
  const AttitudeSetpointT<T> sp =
      position_.update(X, r, ref_.attitude_mode, model_, mass_, u.U1, dt, [this](T& ux, T& uy) {
        ux = this->pass(LoopPoint::kUx, ux);
        uy = this->pass(LoopPoint::kUy, uy);
      });
  const SignalSampleT<T>& phi_ref = sp.phi;
  const SignalSampleT<T>& theta_ref = sp.theta;
  const SignalSampleT<T> psi_ref = sample_as<T>(r.psi);
  this->phi_d_ = phi_ref.value;
  this->theta_d_ = theta_ref.value;
  Channel roll_step{}, pitch_step{}, yaw_step{};
  u.U2 = attitude_channel(roll_, c_[0], c_[1], gamma_[0], X[0] - phi_ref.value, X[1] - phi_ref.rate,
                          phi_ref, {X[3] * X[5], X[1] * abs_value(X[1]), omega_bar * X[3]},
                          comp_[0].xi2, dt, roll_step);
  u.U3 = attitude_channel(
      pitch_, c_[2], c_[3], gamma_[1], X[2] - theta_ref.value, X[3] - theta_ref.rate, theta_ref,
      {X[1] * X[5], X[3] * abs_value(X[3]), omega_bar * X[1]}, comp_[1].xi2, dt, pitch_step);
  u.U4 = attitude_channel(yaw_, c_[4], c_[5], gamma_[2], wrap_angle(X[4] - r.psi.value),
                          X[5] - r.psi.rate, psi_ref, {X[1] * X[3], X[5] * abs_value(X[5]), T(0.0)},
                          comp_[2].xi2, dt, yaw_step);
  if (dt == 0.0) {  // the continuous-time model's δ (linearization only: sims have dt > 0)
    const VirtualInputs<T> got = this->drive_.delivered(s);
    delta_now_ = {tilt * (got.U1 - u.U1), got.U2 - u.U2, got.U3 - u.U3, got.U4 - u.U4};
  }
  last_law_ = u;
  have_last_ = true;
  u.U1 = this->pass(LoopPoint::kU1, u.U1);
  u.U2 = this->pass(LoopPoint::kU2, u.U2);
  u.U3 = this->pass(LoopPoint::kU3, u.U3);
  u.U4 = this->pass(LoopPoint::kU4, u.U4);
  const QuadInput<T> input = this->drive_rotors(s);
  // Adaptation pauses beyond the small-angle range, lane by lane for an ensemble.
  const MaskOf<T> adapting =
      abs_value(primal(X[0])) < kSmallAngleRad && abs_value(primal(X[2])) < kSmallAngleRad;
  if (any_lane(adapting)) {
    apply(roll_, roll_step, 0, adapting);
    apply(pitch_, pitch_step, 4, adapting);
    apply(yaw_, yaw_step, 8, adapting);
    // Altitude adaptation (4.32c) on the compensated z̄12.
    const T z12c = z12 - comp_[3].xi2;
    lambda11_ = select(
        adapting, project(T(lambda11_ + dt * gamma_[3] * z12c * X[11]), lower_[12], upper_[12]),
        lambda11_);
    mass_ = select(adapting, project(T(mass_ - dt * gamma_[3] * z12c * Yz), lower_[13], upper_[13]),
                   mass_);
  }
  return input;
}

template <typename T>
const std::vector<std::string>& AdaptiveBacksteppingT<T>::estimate_names() const {
  static const std::vector<std::string> names = {
      "Ix",       "Iy_minus_Iz", "Kfax",        "Jr_roll", "Iy",   "Iz_minus_Ix", "Kfay",
      "Jr_pitch", "Iz",          "Ix_minus_Iy", "Kfaz",    "Kfdz", "mass"};
  return names;
}

template <typename T>
std::array<double, AdaptiveBacksteppingT<T>::kEstimates> AdaptiveBacksteppingT<T>::estimate_values(
    int lane) const {
  const double d = nominal_.arm_length;
  auto v = [lane](const T& x) { return lane_value(x, lane); };
  // h = I/d, λ = a/b: undo the scaling to physical units.
  return {
      v(roll_.h) * d,  v(roll_.lambda[0]) * d,  -v(roll_.lambda[1]) * d,  -v(roll_.lambda[2]) * d,
      v(pitch_.h) * d, v(pitch_.lambda[0]) * d, -v(pitch_.lambda[1]) * d, v(pitch_.lambda[2]) * d,
      v(yaw_.h),       v(yaw_.lambda[0]),       -v(yaw_.lambda[1]),       -v(lambda11_),
      v(mass_)};
}

template <typename T>
std::array<double, AdaptiveBacksteppingT<T>::kEstimates> AdaptiveBacksteppingT<T>::true_estimates(
    const QuadrotorPlant& plant, double t_end) const {
  const VehicleParams& p = plant.params;
  return {p.Ix,
          p.Iy - p.Iz,
          p.Kfax,
          p.rotor_inertia,
          p.Iy,
          p.Iz - p.Ix,
          p.Kfay,
          p.rotor_inertia,
          p.Iz,
          p.Ix - p.Iy,
          p.Kfaz,
          p.Kfdz,
          plant.mass.at(t_end)};
}

template <typename T>
std::vector<T> AdaptiveBacksteppingT<T>::loop_state() const {
  std::vector<T> v;
  for (const T& f : position_.filter_state()) v.push_back(f);
  for (const Compensator& c : comp_) v.push_back(c.xi1), v.push_back(c.xi2);
  for (const T& u : {last_law_.U1, last_law_.U2, last_law_.U3, last_law_.U4}) v.push_back(u);
  return v;
}

template <typename T>
void AdaptiveBacksteppingT<T>::set_loop_state(const std::vector<T>& v) {
  position_.set_filter_state({v[0], v[1], v[2], v[3]});
  for (int i = 0; i < 4; ++i) comp_[i].xi1 = v[4 + 2 * i], comp_[i].xi2 = v[5 + 2 * i];
  last_law_.U1 = v[12];
  last_law_.U2 = v[13];
  last_law_.U3 = v[14];
  last_law_.U4 = v[15];
  have_last_ = true;
}

template <typename T>
std::vector<T> AdaptiveBacksteppingT<T>::loop_state_rate() const {
  std::vector<T> v;
  for (const T& f : position_.filter_rate()) v.push_back(f);
  // ξ̇ of roll, pitch, yaw and altitude, driven by the same-instant δ (see update()).
  const std::array<std::array<T, 2>, 4> d = {comp_[0].rate(c_[0], c_[1], roll_.h, delta_now_[1]),
                                             comp_[1].rate(c_[2], c_[3], pitch_.h, delta_now_[2]),
                                             comp_[2].rate(c_[4], c_[5], yaw_.h, delta_now_[3]),
                                             comp_[3].rate(c_[10], c_[11], mass_, delta_now_[0])};
  for (const auto& r : d) v.push_back(r[0]), v.push_back(r[1]);
  return v;
}

QUADTUNE_INSTANTIATE_QUADROTOR_LAW(AdaptiveBacksteppingT)

}  // namespace quadtune
