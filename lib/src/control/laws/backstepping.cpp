#include "quadtune/control/laws/backstepping.hpp"

#include <cmath>
#include <numbers>

#include "quadtune/control/law_instances.hpp"
#include "quadtune/model/kinematics.hpp"
#include "quadtune/simd/lane_math.hpp"

namespace quadtune {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr const char* kChannels[6] = {"roll", "pitch", "yaw", "x", "y", "z"};

std::string gain_name(int channel, int which) {
  return std::string(kChannels[channel]) + ".k" + std::to_string(2 * channel + 1 + which);
}

}  // namespace

template <typename T>
BacksteppingGainsT<T> BacksteppingGainsT<T>::from(const std::array<T, 12>& g) {
  BacksteppingGainsT k;
  for (int c = 0; c < 6; ++c) {
    k.ka[c] = g[2 * c];
    k.kb[c] = g[2 * c + 1];
  }
  return k;
}

template <typename T>
NamedGains BacksteppingT<T>::default_gains() {
  // The thesis gives none. Error dynamics per channel: s² + (kA + kB) s + kA kB + 1.
  // Attitude at kA = kB = 8 (poles −8 ± 1j), well inside the 0.02 s rotor speed loop; yaw at 3
  // (its torque authority is 15x smaller); position at 1 (−1 ± 1j, settles in about 4 s);
  // altitude at 2 (−2 ± 1j).
  const double ka[6] = {8.0, 8.0, 3.0, 1.0, 1.0, 2.0};
  std::vector<GainSpec> specs;
  for (int c = 0; c < 6; ++c)
    for (int w = 0; w < 2; ++w)
      specs.push_back({gain_name(c, w), ka[c], 1e-3, c < 3 ? 40.0 : 10.0, "1/s"});
  return NamedGains(std::move(specs));
}

template <typename T>
BacksteppingT<T>::BacksteppingT(const VehicleParams& nominal, const QuadReference& reference,
                                const std::array<T, kGains>& gains, BacksteppingOptions options)
    : QuadrotorLawT<BacksteppingT<T>, T>(nominal, options.drive),
      model_(SynthesisModel::from(nominal)),
      k_(BacksteppingGainsT<T>::from(gains)),
      opt_(options),
      ref_(reference),
      shaper_(reference, options.reference_bandwidth_rad_s),
      position_(k_.ka[3], k_.kb[3], k_.ka[4], k_.kb[4], options.attitude_filter_bandwidth_rad_s,
                options.max_tilt_deg * kDegToRad) {}

template <typename T>
void BacksteppingT<T>::reset(double t0, const QuadState<T>&) {
  shaper_.reset(t0);
  position_.reset();
}

template <typename T>
VirtualInputs<T> BacksteppingT<T>::attitude_altitude_law(
    const SynthesisStateT<T>& X, const T& omega_bar, const SignalSampleT<T>& phi,
    const SignalSampleT<T>& theta, const SignalSampleT<T>& psi, const SignalSampleT<T>& z) const {
  using std::cos;
  VirtualInputs<T> u = attitude_law(X, omega_bar, phi, theta, psi);
  u.U1 = altitude_thrust(X, z, cos(X[0]) * cos(X[2]));
  return u;
}

template <typename T>
VirtualInputs<T> BacksteppingT<T>::attitude_law(const SynthesisStateT<T>& X, const T& omega_bar,
                                                const SignalSampleT<T>& phi,
                                                const SignalSampleT<T>& theta,
                                                const SignalSampleT<T>& psi) const {
  const SynthesisModel& m = model_;
  VirtualInputs<T> u;
  // Roll (3.27): φ̈ = a1 θ̇ψ̇ + a2 φ̇|φ̇| + a3 θ̇Ω̄ + b1 U2.
  const BackstepResult<T> r =
      backstep(X[0] - phi.value, X[1] - phi.rate, phi.accel, k_.ka[0], k_.kb[0]);
  u.U2 = (r.acceleration - m.a1 * X[3] * X[5] - m.a2 * X[1] * abs_value(X[1]) -
          m.a3 * X[3] * omega_bar) *
         m.inverse_b1;
  // Pitch: θ̈ = a4 φ̇ψ̇ + a5 θ̇|θ̇| + a6 φ̇Ω̄ + b2 U3.
  const BackstepResult<T> p =
      backstep(X[2] - theta.value, X[3] - theta.rate, theta.accel, k_.ka[1], k_.kb[1]);
  u.U3 = (p.acceleration - m.a4 * X[1] * X[5] - m.a5 * X[3] * abs_value(X[3]) -
          m.a6 * X[1] * omega_bar) *
         m.inverse_b2;
  // Yaw: ψ̈ = a7 φ̇θ̇ + a8 ψ̇|ψ̇| + b3 U4 (error wrapped to (−π, π]).
  const BackstepResult<T> y =
      backstep(wrap_angle(X[4] - psi.value), X[5] - psi.rate, psi.accel, k_.ka[2], k_.kb[2]);
  u.U4 = (y.acceleration - m.a7 * X[1] * X[3] - m.a8 * X[5] * abs_value(X[5])) * m.inverse_b3;
  return u;
}

template <typename T>
T BacksteppingT<T>::altitude_thrust(const SynthesisStateT<T>& X, const SignalSampleT<T>& z,
                                    const T& cos_tilt) const {
  // Altitude (3.30c with m, as in 4.31c): z̈ = a11 ż − g + cφcθ U1 / m.
  const BackstepResult<T> h =
      backstep(X[10] - z.value, X[11] - z.rate, z.accel, k_.ka[5], k_.kb[5]);
  const T tilt = select(cos_tilt < T(0.1), T(0.1), cos_tilt);  // floor: no blow-up
  return model_.mass / tilt * (h.acceleration - model_.a11 * X[11] + kGravity);
}

template <typename T>
auto BacksteppingT<T>::error_pairs(const SynthesisStateT<T>& X, const SignalSampleT<T>& phi,
                                   const SignalSampleT<T>& theta, const SignalSampleT<T>& psi,
                                   const SignalSampleT<T>& z) const -> std::array<ErrorPair, 4> {
  // Channels roll, pitch, yaw, altitude: state index of the angle/height and gain index.
  const SignalSampleT<T>* refs[4] = {&phi, &theta, &psi, &z};
  const int pos[4] = {0, 2, 4, 10};
  const int gain[4] = {0, 1, 2, 5};
  std::array<ErrorPair, 4> out{};
  for (int c = 0; c < 4; ++c) {
    const T diff = X[pos[c]] - refs[c]->value;
    const T e = c == 2 ? wrap_angle(diff) : diff;
    out[c] = {e, X[pos[c] + 1] - refs[c]->rate + k_.ka[gain[c]] * e, k_.ka[gain[c]],
              k_.kb[gain[c]]};
  }
  return out;
}

template <typename T>
T BacksteppingT<T>::lyapunov(const SynthesisStateT<T>& X, const SignalSampleT<T>& phi,
                             const SignalSampleT<T>& theta, const SignalSampleT<T>& psi,
                             const SignalSampleT<T>& z) const {
  T v(0.0);
  for (const ErrorPair& p : error_pairs(X, phi, theta, psi, z)) v += 0.5 * (p.e * p.e + p.z * p.z);
  return v;
}

template <typename T>
T BacksteppingT<T>::lyapunov_rate(const SynthesisStateT<T>& X, const SignalSampleT<T>& phi,
                                  const SignalSampleT<T>& theta, const SignalSampleT<T>& psi,
                                  const SignalSampleT<T>& z) const {
  T v(0.0);
  for (const ErrorPair& p : error_pairs(X, phi, theta, psi, z))
    v -= p.ka * p.e * p.e + p.kb * p.z * p.z;
  return v;
}

template <typename T>
QuadInput<T> BacksteppingT<T>::control_law(const QuadState<T>& s, double dt,
                                           const EulerTrig<T>& trig,
                                           const QuadReferenceSample& ref) {
  const auto [r, X, omega_bar] = backstepping_tick(shaper_, ref, dt, s, trig);
  // Thrust first: it sets ux = m ẍcmd / U1 and does not depend on the attitude set-points.
  const T thrust = altitude_thrust(X, sample_as<T>(r.z), trig.cphi * trig.cth);
  const AttitudeSetpointT<T> sp = position_.update(X, r, ref_.attitude_mode, model_, T(model_.mass),
                                                   thrust, dt, [this](T& ux, T& uy) {
                                                     ux = this->pass(LoopPoint::kUx, ux);
                                                     uy = this->pass(LoopPoint::kUy, uy);
                                                   });
  this->phi_d_ = sp.phi.value;
  this->theta_d_ = sp.theta.value;
  VirtualInputs<T>& u = this->u_;
  u = attitude_law(X, omega_bar, sp.phi, sp.theta, sample_as<T>(r.psi));
  u.U1 = this->pass(LoopPoint::kU1, thrust);
  u.U2 = this->pass(LoopPoint::kU2, u.U2);
  u.U3 = this->pass(LoopPoint::kU3, u.U3);
  u.U4 = this->pass(LoopPoint::kU4, u.U4);
  return this->drive_rotors(s);
}

template <typename T>
std::vector<T> BacksteppingT<T>::loop_state() const {
  const auto f = position_.filter_state();
  return {f.begin(), f.end()};
}

template <typename T>
void BacksteppingT<T>::set_loop_state(const std::vector<T>& v) {
  position_.set_filter_state({v[0], v[1], v[2], v[3]});
}

template <typename T>
std::vector<T> BacksteppingT<T>::loop_state_rate() const {
  const auto f = position_.filter_rate();
  return {f.begin(), f.end()};
}

QUADTUNE_INSTANTIATE_QUADROTOR_LAW(BacksteppingT)
#ifndef QUADTUNE_ISA_OBJECT
template struct BacksteppingGainsT<double>;
#endif

}  // namespace quadtune
