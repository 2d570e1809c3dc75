#include "quadtune/control/backstepping.hpp"

#include <cmath>
#include <numbers>

#include "quadtune/model/kinematics.hpp"

namespace quadtune {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr const char* kChannels[6] = {"roll", "pitch", "yaw", "x", "y", "z"};

std::string gain_name(int channel, int which) {
  return std::string(kChannels[channel]) + ".k" + std::to_string(2 * channel + 1 + which);
}

double omega_bar_of(const QuadState<double>& s) {
  return s[idx::w1] - s[idx::w1 + 1] + s[idx::w1 + 2] - s[idx::w1 + 3];  // (2.35)
}

}  // namespace

BacksteppingGains BacksteppingGains::from(const NamedGains& g) {
  BacksteppingGains k;
  for (int c = 0; c < 6; ++c) {
    k.ka[c] = g.get(gain_name(c, 0));
    k.kb[c] = g.get(gain_name(c, 1));
  }
  return k;
}

NamedGains Backstepping::default_gains() {
  // The thesis gives none. Error dynamics per channel: s² + (kA + kB) s + kA kB + 1.
  // Attitude at kA = kB = 8 (poles −8 ± 1j), well inside the 20 ms rotor speed loop; yaw at 3
  // (its torque authority is 15x smaller); position at 1 (−1 ± 1j, settles in about 4 s);
  // altitude at 2 (−2 ± 1j).
  const double ka[6] = {8.0, 8.0, 3.0, 1.0, 1.0, 2.0};
  std::vector<GainSpec> specs;
  for (int c = 0; c < 6; ++c)
    for (int w = 0; w < 2; ++w)
      specs.push_back({gain_name(c, w), ka[c], 1e-3, c < 3 ? 40.0 : 10.0, w ? "1/s" : "1/s"});
  return NamedGains(std::move(specs));
}

SynthesisState synthesis_state(const QuadState<double>& s) {
  const Eigen::Vector3d eta_dot =
      EulerTrig<double>(s[idx::phi], s[idx::theta]).euler_rates(s[idx::p], s[idx::q], s[idx::r]);
  return {s[idx::phi], eta_dot[0], s[idx::theta], eta_dot[1], s[idx::psi], eta_dot[2],
          s[idx::x],   s[idx::vx], s[idx::y],     s[idx::vy], s[idx::z],   s[idx::vz]};
}

Backstepping::Backstepping(const VehicleParams& nominal, const QuadReference& reference,
                           const NamedGains& gains, BacksteppingOptions options)
    : QuadrotorControllerBase(nominal, options.drive),
      model_(SynthesisModel::from(nominal)),
      k_(BacksteppingGains::from(gains)),
      opt_(options),
      ref_(reference),
      shaper_(reference, options.reference_bandwidth_rad_s),
      position_(k_.ka[3], k_.kb[3], k_.ka[4], k_.kb[4], options.attitude_filter_bandwidth_rad_s,
                options.max_tilt_deg * kDegToRad) {}

void Backstepping::reset(double t0, const QuadState<double>&) {
  shaper_.reset(t0);
  position_.reset();
}

VirtualInputs<double> Backstepping::attitude_altitude_law(const SynthesisState& X, double omega_bar,
                                                          const SignalSample& phi,
                                                          const SignalSample& theta,
                                                          const SignalSample& psi,
                                                          const SignalSample& z) const {
  VirtualInputs<double> u = attitude_law(X, omega_bar, phi, theta, psi);
  u.U1 = altitude_thrust(X, z);
  return u;
}

VirtualInputs<double> Backstepping::attitude_law(const SynthesisState& X, double omega_bar,
                                                 const SignalSample& phi, const SignalSample& theta,
                                                 const SignalSample& psi) const {
  const SynthesisModel& m = model_;
  VirtualInputs<double> u;
  // Roll (3.27): φ̈ = a1 θ̇ψ̇ + a2 φ̇|φ̇| + a3 θ̇Ω̄ + b1 U2.
  const BackstepResult r =
      backstep(X[0] - phi.value, X[1] - phi.rate, phi.accel, k_.ka[0], k_.kb[0]);
  u.U2 = (r.acceleration - m.a1 * X[3] * X[5] - m.a2 * X[1] * std::abs(X[1]) -
          m.a3 * X[3] * omega_bar) /
         m.b1;
  // Pitch: θ̈ = a4 φ̇ψ̇ + a5 θ̇|θ̇| + a6 φ̇Ω̄ + b2 U3.
  const BackstepResult p =
      backstep(X[2] - theta.value, X[3] - theta.rate, theta.accel, k_.ka[1], k_.kb[1]);
  u.U3 = (p.acceleration - m.a4 * X[1] * X[5] - m.a5 * X[3] * std::abs(X[3]) -
          m.a6 * X[1] * omega_bar) /
         m.b2;
  // Yaw: ψ̈ = a7 φ̇θ̇ + a8 ψ̇|ψ̇| + b3 U4 (error wrapped to (−π, π]).
  const BackstepResult y =
      backstep(wrap_angle(X[4] - psi.value), X[5] - psi.rate, psi.accel, k_.ka[2], k_.kb[2]);
  u.U4 = (y.acceleration - m.a7 * X[1] * X[3] - m.a8 * X[5] * std::abs(X[5])) / m.b3;
  return u;
}

double Backstepping::altitude_thrust(const SynthesisState& X, const SignalSample& z) const {
  // Altitude (3.30c with m, as in 4.31c): z̈ = a11 ż − g + cφcθ U1 / m.
  const BackstepResult h = backstep(X[10] - z.value, X[11] - z.rate, z.accel, k_.ka[5], k_.kb[5]);
  const double tilt = std::max(std::cos(X[0]) * std::cos(X[2]), 0.1);  // floor: no blow-up
  return model_.mass / tilt * (h.acceleration - model_.a11 * X[11] + kGravity);
}

std::array<Backstepping::ErrorPair, 4> Backstepping::error_pairs(const SynthesisState& X,
                                                                 const SignalSample& phi,
                                                                 const SignalSample& theta,
                                                                 const SignalSample& psi,
                                                                 const SignalSample& z) const {
  // Channels roll, pitch, yaw, altitude: state index of the angle/height and gain index.
  const SignalSample* refs[4] = {&phi, &theta, &psi, &z};
  const int pos[4] = {0, 2, 4, 10};
  const int gain[4] = {0, 1, 2, 5};
  std::array<ErrorPair, 4> out{};
  for (int c = 0; c < 4; ++c) {
    const double diff = X[pos[c]] - refs[c]->value;
    const double e = c == 2 ? wrap_angle(diff) : diff;
    out[c] = {e, X[pos[c] + 1] - refs[c]->rate + k_.ka[gain[c]] * e, k_.ka[gain[c]],
              k_.kb[gain[c]]};
  }
  return out;
}

double Backstepping::lyapunov(const SynthesisState& X, const SignalSample& phi,
                              const SignalSample& theta, const SignalSample& psi,
                              const SignalSample& z) const {
  double v = 0.0;
  for (const ErrorPair& p : error_pairs(X, phi, theta, psi, z)) v += 0.5 * (p.e * p.e + p.z * p.z);
  return v;
}

double Backstepping::lyapunov_rate(const SynthesisState& X, const SignalSample& phi,
                                   const SignalSample& theta, const SignalSample& psi,
                                   const SignalSample& z) const {
  double v = 0.0;
  for (const ErrorPair& p : error_pairs(X, phi, theta, psi, z))
    v -= p.ka * p.e * p.e + p.kb * p.z * p.z;
  return v;
}

QuadInput<double> Backstepping::update(double t, const QuadState<double>& s, double dt) {
  const SmoothReference& r = shaper_.update(t, dt);
  const SynthesisState X = synthesis_state(s);
  const double omega_bar = omega_bar_of(s);
  // Thrust first: it sets ux = m ẍcmd / U1 and does not depend on the attitude set-points.
  const double thrust = altitude_thrust(X, r.z);
  const AttitudeSetpoint sp = position_.update(X, r, ref_.attitude_mode, model_, model_.mass,
                                               thrust, dt, [this](double& ux, double& uy) {
                                                 ux = pass(LoopPoint::kUx, ux);
                                                 uy = pass(LoopPoint::kUy, uy);
                                               });
  phi_d_ = sp.phi.value;
  theta_d_ = sp.theta.value;
  u_ = attitude_law(X, omega_bar, sp.phi, sp.theta, r.psi);
  u_.U1 = pass(LoopPoint::kU1, thrust);
  u_.U2 = pass(LoopPoint::kU2, u_.U2);
  u_.U3 = pass(LoopPoint::kU3, u_.U3);
  u_.U4 = pass(LoopPoint::kU4, u_.U4);
  return drive_rotors(s);
}

std::vector<double> Backstepping::loop_state() const {
  const auto f = position_.filter_state();
  return {f.begin(), f.end()};
}

void Backstepping::set_loop_state(const std::vector<double>& v) {
  position_.set_filter_state({v[0], v[1], v[2], v[3]});
}

}  // namespace quadtune
