#include "quadtune/control/laws/cascade_pid.hpp"

#include <cmath>
#include <numbers>

#include "quadtune/control/attitude_command.hpp"
#include "quadtune/control/law_instances.hpp"
#include "quadtune/model/kinematics.hpp"
#include "quadtune/simd/lane_math.hpp"

namespace quadtune {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

void add_loop(std::vector<GainSpec>& specs, const std::string& loop, PidGains value, PidGains upper,
              const std::string& unit) {
  specs.push_back({loop + ".kp", value.kp, 0.0, upper.kp, unit + "/unit error"});
  specs.push_back({loop + ".ki", value.ki, 0.0, upper.ki, unit + "/(unit error s)"});
  specs.push_back({loop + ".kd", value.kd, 0.0, upper.kd, unit + "/(unit error/s)"});
}

}  // namespace

template <typename T>
NamedGains CascadePidT<T>::default_gains() {
  std::vector<GainSpec> s;
  add_loop(s, "x", {0.07, 0.0, 0.5}, {2.0, 1.0, 5.0}, "1");        // ux per m
  add_loop(s, "y", {0.1, 0.0, 0.7}, {2.0, 1.0, 5.0}, "1");         // uy per m
  add_loop(s, "U1", {18.0, 8.0, 12.0}, {100.0, 50.0, 50.0}, "N");  // per m
  add_loop(s, "U2", {1.0, 0.0, 0.8}, {20.0, 10.0, 10.0}, "N");     // per rad
  add_loop(s, "U3", {0.5, 0.0, 4.0}, {20.0, 10.0, 10.0}, "N");     // per rad
  add_loop(s, "U4", {1.2, 0.0, 1.2}, {10.0, 5.0, 10.0}, "N m");    // per rad
  return NamedGains(std::move(s));
}

namespace {

// The attitude-loop crossover [rad/s] at which the vehicle's rotors and sensing take 30° of
// phase: the rotor lag, the gyro and D-term filters and the motor delay take
//   atan(ω τ_rotor) + atan(ω/ω_gyro) + atan(ω/ω_dterm) + ω τ_delay,
// which this bisects. A DC motor's lag is that of the drive's speed loop (1/kω).
double attitude_crossover_limit(const VehicleParams& v) {
  const double tau_rotor = v.motor.model == RotorModel::kFirstOrder
                               ? v.motor.time_constant_up_s
                               : 1.0 / RotorDriveOptions{}.speed_gain_per_s;
  const SensingParams& s = v.sensing;
  const auto lag = [&](double w) {
    double phi = std::atan(w * tau_rotor) + w * s.motor_delay_s;
    if (s.gyro_cutoff_hz > 0.0) phi += std::atan(w / (2.0 * std::numbers::pi * s.gyro_cutoff_hz));
    if (s.dterm_cutoff_hz > 0.0) phi += std::atan(w / (2.0 * std::numbers::pi * s.dterm_cutoff_hz));
    return phi;
  };
  double lo = 0.0, hi = 1e5;
  for (int i = 0; i < 200 && hi - lo > 1e-9 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (lag(mid) < std::numbers::pi / 6.0 ? lo : hi) = mid;
  }
  return lo;
}

}  // namespace

NamedGains cascade_pid_gains_for(NamedGains thesis_gains, const VehicleParams& v) {
  const VehicleParams t = thesis_vehicle();
  if (v.mass == t.mass && v.Ix == t.Ix && v.Iy == t.Iy && v.Iz == t.Iz &&
      v.arm_length == t.arm_length && !v.sensing.any())
    return thesis_gains;
  const auto factor = [&](const std::string& name) {
    if (name.rfind("U1.", 0) == 0) return v.mass / t.mass;
    if (name.rfind("U2.", 0) == 0) return (v.Ix / v.arm_length) / (t.Ix / t.arm_length);
    if (name.rfind("U3.", 0) == 0) return (v.Iy / v.arm_length) / (t.Iy / t.arm_length);
    if (name.rfind("U4.", 0) == 0) return v.Iz / t.Iz;
    return 1.0;
  };
  std::vector<GainSpec> specs = thesis_gains.specs();
  for (GainSpec& g : specs) {
    const double k = factor(g.name);
    g.value *= k;
    g.lower *= k;
    g.upper *= k;
  }
  // Seen through filters and a delay, each attitude loop is designed from its inertia instead:
  // J s² φ = kp (φd − φ) − kd s φ (the derivative acts on the measured rate; J = I/d for roll
  // and pitch, whose U2 and U3 are forces at the arm, Iz for yaw). At its crossover ωc the D
  // term dominates, kd = ωc J; the PD's zero sits a third below it, kp = kd ωc / 3, leading by
  // atan 3 = 71.6°, and the set-point poles are damped (ζ = √3/2). ωc is where the rotor lag,
  // filters and delay take 30°, which leaves about 90° − 18° − 30° = 42° of phase margin. The
  // tuner searches kp and kd within four times these (the thesis's ranges, carried, reach
  // ten times past the crossover the filters allow). The thesis's own loops, with perfect
  // sensing, are left as Table 3.3 has them.
  if (v.sensing.any()) {
    const double wc = attitude_crossover_limit(v);
    const auto design = [&](const std::string& name, double value) {
      for (GainSpec& g : specs)
        if (g.name == name) g.value = value, g.lower = 0.0, g.upper = 4.0 * value;
    };
    const struct {
      const char* loop;
      double J;  // [kg m] roll and pitch, [kg m²] yaw
    } loops[] = {{"U2", v.Ix / v.arm_length}, {"U3", v.Iy / v.arm_length}, {"U4", v.Iz}};
    for (const auto& l : loops) {
      design(std::string(l.loop) + ".kd", wc * l.J);
      design(std::string(l.loop) + ".kp", wc * l.J * wc / 3.0);
    }
  }
  return NamedGains(std::move(specs));
}

template <typename T>
CascadePidT<T>::CascadePidT(const VehicleParams& nominal, const QuadReference& reference,
                            const std::array<T, kGains>& g, CascadePidOptions options)
    : QuadrotorLawT<CascadePidT<T>, T>(nominal, options.drive),
      v_(nominal),
      ref_(reference),
      opt_(options) {
  const double w_max = this->drive_.max_speed();
  const double thrust_max = 4.0 * v_.lift_coefficient * w_max * w_max;  // [N]
  const double force_max = v_.lift_coefficient * w_max * w_max;         // |U2|, |U3| [N]
  const double yaw_max = 2.0 * v_.drag_coefficient * w_max * w_max;     // |U4| [N m]
  const double n_max = std::sin(opt_.max_tilt_deg * kDegToRad);
  sin_max_tilt_ = n_max;  // the tilt limit's sine, for (3.5) on every tick
  const double weight = v_.mass * kGravity;
  const double z_lo = opt_.feedforward == GravityFeedforward::kNone ? 0.0 : -weight;
  const double z_hi =
      opt_.feedforward == GravityFeedforward::kNone ? thrust_max : thrust_max - weight;
  auto loop = [&](int k) { return PidGainsT<T>{g[3 * k], g[3 * k + 1], g[3 * k + 2]}; };
  x_ = PidAxisT<T>(loop(0), -n_max, n_max);
  y_ = PidAxisT<T>(loop(1), -n_max, n_max);
  z_ = PidAxisT<T>(loop(2), z_lo, z_hi);
  roll_ = PidAxisT<T>(loop(3), -force_max, force_max);
  pitch_ = PidAxisT<T>(loop(4), -force_max, force_max);
  yaw_ = PidAxisT<T>(loop(5), -yaw_max, yaw_max);
}

template <typename T>
void CascadePidT<T>::reset(double, const QuadState<T>&) {
  for (PidAxisT<T>* a : {&x_, &y_, &z_, &roll_, &pitch_, &yaw_}) a->reset();
}

template <typename T>
std::array<T, 6> CascadePidT<T>::integrals() const {
  return {x_.integral(),    y_.integral(),     z_.integral(),
          roll_.integral(), pitch_.integral(), yaw_.integral()};
}

template <typename T>
void CascadePidT<T>::set_integrals(const std::array<T, 6>& v) {
  PidAxisT<T>* axes[6] = {&x_, &y_, &z_, &roll_, &pitch_, &yaw_};
  for (int i = 0; i < 6; ++i) axes[i]->set_integral(v[i]);
}

template <typename T>
std::array<T, 6> CascadePidT<T>::integrated_errors() const {
  return {x_.last_error(),    y_.last_error(),     z_.last_error(),
          roll_.last_error(), pitch_.last_error(), yaw_.last_error()};
}

template <typename T>
QuadInput<T> CascadePidT<T>::control_law(const QuadState<T>& s, double dt, const EulerTrig<T>& trig,
                                         const QuadReferenceSample& r) {
  const SignalSample& psi_ref = r.psi;
  if (ref_.attitude_mode) {
    this->phi_d_ = T(r.phi.value);
    this->theta_d_ = T(r.theta.value);
  } else {
    const SignalSample &xr = r.x, &yr = r.y;  // (3.11a-b)
    heading_.at(psi_ref.value);
    const T ux =
        this->pass(LoopPoint::kUx, x_.update(xr.value - s[idx::x], xr.rate - s[idx::vx], dt));
    const T uy =
        this->pass(LoopPoint::kUy, y_.update(yr.value - s[idx::y], yr.rate - s[idx::vy], dt));
    const TiltCommandT<T> tilt = attitude_from_thrust_direction(ux, uy, heading_, sin_max_tilt_);
    this->phi_d_ = tilt.phi_rad;
    this->theta_d_ = tilt.theta_rad;
  }
  const SignalSample& zr = r.z;  // (3.11c)
  const T u1_pid = z_.update(zr.value - s[idx::z], zr.rate - s[idx::vz], dt);
  const double weight = v_.mass * kGravity;
  const T tilt_cos = trig.cphi * trig.cth;
  const T cos_tilt = select(primal(tilt_cos) < 0.1, T(0.1), tilt_cos);  // floor: no blow-up
  VirtualInputs<T>& u = this->u_;
  switch (opt_.feedforward) {
    case GravityFeedforward::kNone:
      u.U1 = u1_pid;
      break;
    case GravityFeedforward::kConstant:
      u.U1 = weight + u1_pid;
      break;
    case GravityFeedforward::kTiltCompensated:
      u.U1 = (weight + u1_pid) / cos_tilt;
      break;
  }
  u.U1 = this->pass(LoopPoint::kU1, u.U1);
  const EulerRatesT<T> eta_dot = trig.euler_rates(s[idx::p], s[idx::q], s[idx::r]);
  u.U2 = this->pass(LoopPoint::kU2,
                    roll_.update(this->phi_d_ - s[idx::phi], -eta_dot.phi, dt));  // (3.10a)
  u.U3 = this->pass(LoopPoint::kU3,
                    pitch_.update(this->theta_d_ - s[idx::theta], -eta_dot.theta, dt));  // (3.10b)
  u.U4 = this->pass(LoopPoint::kU4, yaw_.update(wrap_angle(T(psi_ref.value - s[idx::psi])),
                                                psi_ref.rate - eta_dot.psi, dt));  // (3.10c)
  return this->drive_rotors(s);
}

QUADTUNE_INSTANTIATE_QUADROTOR_LAW(CascadePidT)

}  // namespace quadtune
