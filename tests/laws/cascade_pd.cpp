#include "laws/cascade_pd.hpp"

#include <cmath>
#include <numbers>

#include "quadtune/control/law_instances.hpp"

namespace quadtune {

template <typename T>
NamedGains CascadePdT<T>::default_gains() {
  // Table 3.3's kp and kd (SPEC §4.1) with the PID's tuner bounds, in Loop order.
  struct Row {
    const char* loop;
    double kp, kd, kp_max, kd_max;
    const char* unit;
  };
  const Row rows[kLoops] = {
      {"x", 0.07, 0.5, 2.0, 5.0, "1"},      {"y", 0.1, 0.7, 2.0, 5.0, "1"},
      {"z", 18.0, 12.0, 100.0, 50.0, "N"},  {"roll", 1.0, 0.8, 20.0, 10.0, "N"},
      {"pitch", 0.5, 4.0, 20.0, 10.0, "N"}, {"yaw", 1.2, 1.2, 10.0, 10.0, "N m"}};
  std::vector<GainSpec> s;
  for (const Row& w : rows) {
    const std::string loop = w.loop, unit = w.unit;
    s.push_back({loop + ".kp", w.kp, 0.0, w.kp_max, unit + "/unit error"});
    s.push_back({loop + ".kd", w.kd, 0.0, w.kd_max, unit + "/(unit error/s)"});
  }
  return NamedGains(std::move(s));
}

template <typename T>
CascadePdT<T>::CascadePdT(const VehicleParams& v, const QuadReference& r,
                          const std::array<T, kGains>& g, CascadePidOptions o)
    : QuadrotorLawT<CascadePdT<T>, T>(v, o.drive),
      ref_(r),
      weight_(v.mass * kGravity),
      sin_max_tilt_(std::sin(o.max_tilt_deg * std::numbers::pi / 180.0)) {
  // The PID's output limits: the tilt limit's sine on ux, uy; what four rotors at full speed
  // give beyond the weight on z; one rotor's and two rotors' torque on the attitude loops.
  const double w_max = this->drive_.max_speed();
  const double thrust_max = 4.0 * v.lift_coefficient * w_max * w_max;  // [N]
  const double force_max = v.lift_coefficient * w_max * w_max;         // [N]
  const double yaw_max = 2.0 * v.drag_coefficient * w_max * w_max;     // [N m]
  const double limit[kLoops] = {sin_max_tilt_, sin_max_tilt_, 0.0, force_max, force_max, yaw_max};
  for (int k = 0; k < kLoops; ++k) loop_[k] = {g[2 * k], g[2 * k + 1], -limit[k], limit[k]};
  loop_[kZ].lower = -weight_;
  loop_[kZ].upper = thrust_max - weight_;
}

template <typename T>
QuadInput<T> CascadePdT<T>::control_law(const QuadState<T>& s, double, const EulerTrig<T>& trig,
                                        const QuadReferenceSample& r) {
  if (ref_.attitude_mode) {
    this->phi_d_ = T(r.phi.value);
    this->theta_d_ = T(r.theta.value);
  } else {
    heading_.at(r.psi.value);
    const T ux =
        this->pass(LoopPoint::kUx, loop_[kX].update(r.x.value - s[idx::x], r.x.rate - s[idx::vx]));
    const T uy =
        this->pass(LoopPoint::kUy, loop_[kY].update(r.y.value - s[idx::y], r.y.rate - s[idx::vy]));
    const TiltCommandT<T> tilt = attitude_from_thrust_direction(ux, uy, heading_, sin_max_tilt_);
    this->phi_d_ = tilt.phi_rad;
    this->theta_d_ = tilt.theta_rad;
  }
  // Tilt-compensated gravity feed-forward, the PID's default (SPEC §4.1), with its floor.
  const T tilt_cos = trig.cphi * trig.cth;
  const T cos_tilt = select(primal(tilt_cos) < 0.1, T(0.1), tilt_cos);
  const T thrust_pd = loop_[kZ].update(r.z.value - s[idx::z], r.z.rate - s[idx::vz]);
  const EulerRatesT<T> eta_dot = trig.euler_rates(s[idx::p], s[idx::q], s[idx::r]);
  VirtualInputs<T>& u = this->u_;
  u.U1 = this->pass(LoopPoint::kU1, (weight_ + thrust_pd) / cos_tilt);
  u.U2 = this->pass(LoopPoint::kU2, loop_[kRoll].update(this->phi_d_ - s[idx::phi], -eta_dot.phi));
  u.U3 = this->pass(LoopPoint::kU3,
                    loop_[kPitch].update(this->theta_d_ - s[idx::theta], -eta_dot.theta));
  u.U4 = this->pass(LoopPoint::kU4, loop_[kYaw].update(wrap_angle(T(r.psi.value - s[idx::psi])),
                                                       r.psi.rate - eta_dot.psi));
  return this->drive_rotors(s);
}

QUADTUNE_INSTANTIATE_QUADROTOR_LAW(CascadePdT)

}  // namespace quadtune
