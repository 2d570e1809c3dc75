#include "quadtune/control/cascade_pid.hpp"

#include <cmath>

#include "quadtune/control/attitude_command.hpp"
#include "quadtune/model/kinematics.hpp"

namespace quadtune {
namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

PidGains gains_of(const NamedGains& g, const std::string& loop) {
  return {g.get(loop + ".kp"), g.get(loop + ".ki"), g.get(loop + ".kd")};
}

void add_loop(std::vector<GainSpec>& specs, const std::string& loop, PidGains value, PidGains upper,
              const std::string& unit) {
  specs.push_back({loop + ".kp", value.kp, 0.0, upper.kp, unit + "/unit error"});
  specs.push_back({loop + ".ki", value.ki, 0.0, upper.ki, unit + "/(unit error s)"});
  specs.push_back({loop + ".kd", value.kd, 0.0, upper.kd, unit + "/(unit error/s)"});
}

}  // namespace

NamedGains CascadePid::default_gains() {
  std::vector<GainSpec> s;
  add_loop(s, "x", {0.07, 0.0, 0.5}, {2.0, 1.0, 5.0}, "1");        // ux per m
  add_loop(s, "y", {0.1, 0.0, 0.7}, {2.0, 1.0, 5.0}, "1");         // uy per m
  add_loop(s, "U1", {18.0, 8.0, 12.0}, {100.0, 50.0, 50.0}, "N");  // per m
  add_loop(s, "U2", {1.0, 0.0, 0.8}, {20.0, 10.0, 10.0}, "N");     // per rad
  add_loop(s, "U3", {0.5, 0.0, 4.0}, {20.0, 10.0, 10.0}, "N");     // per rad
  add_loop(s, "U4", {1.2, 0.0, 1.2}, {10.0, 5.0, 10.0}, "N m");    // per rad
  return NamedGains(std::move(s));
}

CascadePid::CascadePid(const VehicleParams& nominal, const QuadReference& reference,
                       const NamedGains& gains, CascadePidOptions options)
    : QuadrotorControllerBase(nominal, options.drive), v_(nominal), ref_(reference), opt_(options) {
  const double w_max = drive_.max_speed();
  const double thrust_max = 4.0 * v_.lift_coefficient * w_max * w_max;  // [N]
  const double force_max = v_.lift_coefficient * w_max * w_max;         // |U2|, |U3| [N]
  const double yaw_max = 2.0 * v_.drag_coefficient * w_max * w_max;     // |U4| [N m]
  const double n_max = std::sin(opt_.max_tilt_deg * kDegToRad);
  sin_max_tilt_ = n_max;  // the tilt limit's sine, for (3.5) on every tick
  const double weight = v_.mass * kGravity;
  const double z_lo = opt_.feedforward == GravityFeedforward::kNone ? 0.0 : -weight;
  const double z_hi =
      opt_.feedforward == GravityFeedforward::kNone ? thrust_max : thrust_max - weight;
  x_ = PidAxis(gains_of(gains, "x"), -n_max, n_max);
  y_ = PidAxis(gains_of(gains, "y"), -n_max, n_max);
  z_ = PidAxis(gains_of(gains, "U1"), z_lo, z_hi);
  roll_ = PidAxis(gains_of(gains, "U2"), -force_max, force_max);
  pitch_ = PidAxis(gains_of(gains, "U3"), -force_max, force_max);
  yaw_ = PidAxis(gains_of(gains, "U4"), -yaw_max, yaw_max);
}

void CascadePid::reset(double, const QuadState<double>&) {
  for (PidAxis* a : {&x_, &y_, &z_, &roll_, &pitch_, &yaw_}) a->reset();
}

QuadInput<double> CascadePid::update(double t, const QuadState<double>& s, double dt) {
  const SignalSample psi_ref = ref_.psi.at(t);
  if (ref_.attitude_mode) {
    phi_d_ = ref_.phi.at(t).value;
    theta_d_ = ref_.theta.at(t).value;
  } else {
    const SignalSample xr = ref_.x.at(t), yr = ref_.y.at(t);  // (3.11a-b)
    const double ux = x_.update(xr.value - s[idx::x], xr.rate - s[idx::vx], dt);
    const double uy = y_.update(yr.value - s[idx::y], yr.rate - s[idx::vy], dt);
    const TiltCommand tilt = attitude_from_thrust_direction(ux, uy, psi_ref.value, sin_max_tilt_);
    phi_d_ = tilt.phi_rad;
    theta_d_ = tilt.theta_rad;
  }
  const SignalSample zr = ref_.z.at(t);  // (3.11c)
  const double u1_pid = z_.update(zr.value - s[idx::z], zr.rate - s[idx::vz], dt);
  const double weight = v_.mass * kGravity;
  const EulerTrig<double> trig(s[idx::phi], s[idx::theta]);
  const double cos_tilt = std::max(trig.cphi * trig.cth, 0.1);  // floor: no thrust blow-up
  switch (opt_.feedforward) {
    case GravityFeedforward::kNone:
      u_.U1 = u1_pid;
      break;
    case GravityFeedforward::kConstant:
      u_.U1 = weight + u1_pid;
      break;
    case GravityFeedforward::kTiltCompensated:
      u_.U1 = (weight + u1_pid) / cos_tilt;
      break;
  }
  const Eigen::Vector3d eta_dot = trig.euler_rates(s[idx::p], s[idx::q], s[idx::r]);  // (2.11)
  u_.U2 = roll_.update(phi_d_ - s[idx::phi], -eta_dot[0], dt);                        // (3.10a)
  u_.U3 = pitch_.update(theta_d_ - s[idx::theta], -eta_dot[1], dt);                   // (3.10b)
  u_.U4 = yaw_.update(wrap_angle(psi_ref.value - s[idx::psi]), psi_ref.rate - eta_dot[2], dt);
  return drive_rotors(s);
}

}  // namespace quadtune
