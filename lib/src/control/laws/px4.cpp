#include "quadtune/control/laws/px4.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <numbers>

#include "quadtune/control/law_instances.hpp"
#include "quadtune/model/kinematics.hpp"
#include "quadtune/simd/lane_math.hpp"

namespace quadtune {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr double kTwoPi = 2.0 * std::numbers::pi;

// The gains' positions in default_gains().
enum Gain : int {
  kRollRateP,
  kRollRateI,
  kRollRateD,
  kPitchRateP,
  kPitchRateI,
  kPitchRateD,
  kYawRateP,
  kYawRateI,
  kYawRateD,
  kRollP,
  kPitchP,
  kYawP,
  kXyP,
  kXyVelP,
  kXyVelI,
  kXyVelD,
  kZP,
  kZVelP,
  kZVelI,
  kZVelD,
  kRollIntLim,
  kPitchIntLim,
  kYawIntLim,
  kRollRateMax,
  kPitchRateMax,
  kYawRateMax,
  kYawWeight,
  kYawTorqueCutoff,
  kThrustHover,
  kTiltMax,
};

// PX4 defaults that are not gains here (see px4.hpp).
constexpr double kThrustMin = 0.12;            // MPC_THR_MIN [normalized]
constexpr double kThrustMax = 1.0;             // MPC_THR_MAX
constexpr double kThrustXyMargin = 0.3;        // MPC_THR_XY_MARG
constexpr double kXyVelocityMax = 12.0;        // MPC_XY_VEL_MAX [m/s]
constexpr double kClimbMax = 3.0;              // MPC_Z_VEL_MAX_UP [m/s]
constexpr double kDescentMax = 1.5;            // MPC_Z_VEL_MAX_DN [m/s]
constexpr double kVelocityDerivativeHz = 5.0;  // MPC_VELD_LP
// PX4's rate integrator gives less weight to large errors: i_factor = 1 − (e / 400°/s)².
constexpr double kIntegratorFadeRadS = 400.0 * kDegToRad;
// IMU_DGYRO_CUTOFF's default (30 Hz, second order) as the first-order corner with its low-
// frequency lag, for a vehicle whose sensing has no D-term filter.
const double kDefaultDtermHz = 30.0 / std::sqrt(2.0);

template <typename T>
T max_of(const T& a, const T& b) {
  return select(a < b, b, a);
}
template <typename T>
T min_of(const T& a, const T& b) {
  return select(b < a, b, a);
}
template <typename T>
T clamp_to(const T& x, const T& lo, const T& hi) {
  return min_of(max_of(x, lo), hi);
}

// A first-order low-pass at w [rad/s] on u with state z, returning the derivative of its
// output: the filtered derivative s w/(s + w) u. dt > 0 steps it exactly (ZOH on u; alpha =
// 1 − e^{−w dt}); dt = 0 gives the continuous form at the current state. z_rate receives ż.
template <typename T>
T filtered_derivative(const T& u, T& z, double w, double alpha, double dt, T& z_rate) {
  z_rate = w * (u - z);
  if (dt <= 0.0) return z_rate;
  const T step = alpha * (u - z);
  z += step;
  return step * (1.0 / dt);
}

}  // namespace

Px4Normalization::Px4Normalization(const VehicleParams& v) {
  // Effectiveness of each rotor's normalized thrust u_i ∈ [0, 1] (thrust u_i T_max): roll,
  // pitch and yaw torque [N m] and collective thrust [N] (vehicle.hpp's layout: y_i/d, −x_i/d).
  const double w_max = max_rotor_speed(v.motor);
  const double t_max = v.lift_coefficient * w_max * w_max;    // [N] one rotor
  const double km = v.drag_coefficient / v.lift_coefficient;  // [m] yaw torque per thrust
  const RotorLayout& l = v.layout;
  Eigen::Matrix4d E;
  for (int i = 0; i < 4; ++i) {
    E(0, i) = t_max * l.roll[i] * v.arm_length;
    E(1, i) = t_max * l.pitch[i] * v.arm_length;
    E(2, i) = t_max * km * l.yaw[i];
    E(3, i) = t_max;
  }
  const Eigen::Matrix4d M = E.inverse();
  // PX4's normalization of the mix: roll and pitch share the larger of
  // sqrt(|column|² / (rotors in it / 2)); yaw its largest entry; thrust the mean |entry|.
  // Its normalized command then delivers 1/scale on the axis.
  const auto rp_scale = [&](int c) {
    int used = 0;
    for (int i = 0; i < 4; ++i) used += std::abs(M(i, c)) > 1e-3 * M.col(c).cwiseAbs().maxCoeff();
    return std::sqrt(M.col(c).squaredNorm() / (used / 2.0));
  };
  const double rp = std::max(rp_scale(0), rp_scale(1));
  roll_torque_nm = pitch_torque_nm = 1.0 / rp;
  yaw_torque_nm = 1.0 / M.col(2).maxCoeff();
  thrust_n = 1.0 / M.col(3).cwiseAbs().mean();
}

template <typename T>
NamedGains Px4MulticopterT<T>::default_gains() {
  // Values: PX4's defaults; bounds: the tuner's, within PX4's documented min/max
  // (px4_parameter_range); units PX4's. A gain with equal bounds is a parameter held fixed.
  const auto fixed = [](const char* n, double v, const char* unit) {
    return GainSpec{n, v, v, v, unit};
  };
  std::vector<GainSpec> s = {
      {"MC_ROLLRATE_P", 0.15, 0.01, 0.5, "norm. torque/(rad/s)"},
      {"MC_ROLLRATE_I", 0.2, 0.0, 1.0, "norm. torque/rad"},
      {"MC_ROLLRATE_D", 0.003, 0.0, 0.01, "norm. torque/(rad/s²)"},
      {"MC_PITCHRATE_P", 0.15, 0.01, 0.6, "norm. torque/(rad/s)"},
      {"MC_PITCHRATE_I", 0.2, 0.0, 1.0, "norm. torque/rad"},
      {"MC_PITCHRATE_D", 0.003, 0.0, 0.01, "norm. torque/(rad/s²)"},
      {"MC_YAWRATE_P", 0.2, 0.01, 0.6, "norm. torque/(rad/s)"},
      {"MC_YAWRATE_I", 0.1, 0.0, 1.0, "norm. torque/rad"},
      {"MC_YAWRATE_D", 0.0, 0.0, 0.01, "norm. torque/(rad/s²)"},
      {"MC_ROLL_P", 6.5, 0.0, 12.0, "1/s"},
      {"MC_PITCH_P", 6.5, 0.0, 12.0, "1/s"},
      {"MC_YAW_P", 2.8, 0.0, 5.0, "1/s"},
      {"MPC_XY_P", 0.95, 0.0, 2.0, "1/s"},
      {"MPC_XY_VEL_P_ACC", 1.8, 1.2, 5.0, "1/s"},
      {"MPC_XY_VEL_I_ACC", 0.4, 0.0, 5.0, "1/s²"},
      {"MPC_XY_VEL_D_ACC", 0.2, 0.1, 2.0, "1"},
      {"MPC_Z_P", 1.0, 0.1, 1.5, "1/s"},
      {"MPC_Z_VEL_P_ACC", 4.0, 2.0, 15.0, "1/s"},
      {"MPC_Z_VEL_I_ACC", 2.0, 0.2, 3.0, "1/s²"},
      {"MPC_Z_VEL_D_ACC", 0.0, 0.0, 2.0, "1"},
      fixed("MC_RR_INT_LIM", 0.3, "norm. torque"),
      fixed("MC_PR_INT_LIM", 0.3, "norm. torque"),
      fixed("MC_YR_INT_LIM", 0.3, "norm. torque"),
      fixed("MC_ROLLRATE_MAX", 220.0, "deg/s"),
      fixed("MC_PITCHRATE_MAX", 220.0, "deg/s"),
      fixed("MC_YAWRATE_MAX", 200.0, "deg/s"),
      fixed("MC_YAW_WEIGHT", 0.4, "1"),
      fixed("MC_YAW_TQ_CUTOFF", 2.0, "Hz"),
      fixed("MPC_THR_HOVER", 0.5, "norm. thrust"),
      fixed("MPC_TILTMAX_AIR", 45.0, "deg"),
  };
  return NamedGains(std::move(s));
}

std::optional<Px4ParameterRange> px4_parameter_range(std::string_view name) {
  constexpr double kNone = std::numeric_limits<double>::infinity();
  static const struct {
    std::string_view name;
    double min, max;
  } kRanges[] = {
      {"MC_ROLLRATE_P", 0.01, 0.5},      {"MC_ROLLRATE_I", 0.0, kNone},
      {"MC_ROLLRATE_D", 0.0, 0.01},      {"MC_ROLLRATE_K", 0.01, 5.0},
      {"MC_PITCHRATE_P", 0.01, 0.6},     {"MC_PITCHRATE_I", 0.0, kNone},
      {"MC_PITCHRATE_D", 0.0, kNone},    {"MC_PITCHRATE_K", 0.01, 5.0},
      {"MC_YAWRATE_P", 0.0, 0.6},        {"MC_YAWRATE_I", 0.0, kNone},
      {"MC_YAWRATE_D", 0.0, kNone},      {"MC_YAWRATE_K", 0.01, 5.0},
      {"MC_RR_INT_LIM", 0.0, kNone},     {"MC_PR_INT_LIM", 0.0, kNone},
      {"MC_YR_INT_LIM", 0.0, kNone},     {"MC_ROLL_P", 0.0, 12.0},
      {"MC_PITCH_P", 0.0, 12.0},         {"MC_YAW_P", 0.0, 5.0},
      {"MC_YAW_WEIGHT", 0.0, 1.0},       {"MC_ROLLRATE_MAX", 0.0, 1800.0},
      {"MC_PITCHRATE_MAX", 0.0, 1800.0}, {"MC_YAWRATE_MAX", 0.0, 1800.0},
      {"MC_YAW_TQ_CUTOFF", 0.0, 10.0},   {"MPC_XY_P", 0.0, 2.0},
      {"MPC_XY_VEL_P_ACC", 1.2, 5.0},    {"MPC_XY_VEL_I_ACC", 0.0, 60.0},
      {"MPC_XY_VEL_D_ACC", 0.1, 2.0},    {"MPC_Z_P", 0.1, 1.5},
      {"MPC_Z_VEL_P_ACC", 2.0, 15.0},    {"MPC_Z_VEL_I_ACC", 0.2, 3.0},
      {"MPC_Z_VEL_D_ACC", 0.0, 2.0},     {"MPC_THR_HOVER", 0.1, 0.8},
      {"MPC_TILTMAX_AIR", 20.0, 89.0},
  };
  for (const auto& r : kRanges)
    if (r.name == name) return Px4ParameterRange{r.min, r.max};
  return std::nullopt;
}

NamedGains px4_gains_for(NamedGains g, const VehicleParams& v) {
  const Px4Normalization n(v);
  const double hover = v.mass * kGravity / n.thrust_n;
  std::vector<GainSpec> specs = g.specs();
  for (GainSpec& s : specs)
    if (s.name == "MPC_THR_HOVER") s.value = s.lower = s.upper = hover;
  return NamedGains(std::move(specs));
}

template <typename T>
Px4MulticopterT<T>::Px4MulticopterT(const VehicleParams& nominal, const QuadReference& reference,
                                    const std::array<T, kGains>& g, Px4Options options)
    : QuadrotorLawT<Px4MulticopterT<T>, T>(nominal, options.drive),
      ref_(reference),
      g_(g),
      norm_(nominal),
      arm_m_(nominal.arm_length),
      w_dterm_(kTwoPi * (nominal.sensing.dterm_cutoff_hz > 0.0 ? nominal.sensing.dterm_cutoff_hz
                                                               : kDefaultDtermHz)),
      w_veld_(kTwoPi * kVelocityDerivativeHz) {}

template <typename T>
void Px4MulticopterT<T>::reset(double, const QuadState<T>& x0) {
  for (int j = 0; j < 3; ++j) {
    rate_int_[j] = vel_int_[j] = T(0.0);
    dterm_[j] = x0[idx::p + j];
    veld_[j] = x0[idx::vx + j];
  }
  yaw_torque_ = T(0.0);
  rate_.fill(T(0.0));
}

template <typename T>
std::vector<T> Px4MulticopterT<T>::loop_state() const {
  std::vector<T> v;
  for (const auto* a : {&rate_int_, &dterm_}) v.insert(v.end(), a->begin(), a->end());
  v.push_back(yaw_torque_);
  for (const auto* a : {&vel_int_, &veld_}) v.insert(v.end(), a->begin(), a->end());
  return v;
}

template <typename T>
void Px4MulticopterT<T>::set_loop_state(const std::vector<T>& v) {
  for (int j = 0; j < 3; ++j) {
    rate_int_[j] = v[j];
    dterm_[j] = v[3 + j];
    vel_int_[j] = v[7 + j];
    veld_[j] = v[10 + j];
  }
  yaw_torque_ = v[6];
}

template <typename T>
std::vector<std::string> Px4MulticopterT<T>::loop_state_names() {
  return {"rate_int_roll", "rate_int_pitch", "rate_int_yaw", "dterm_lpf_p", "dterm_lpf_q",
          "dterm_lpf_r",   "yaw_torque_lpf", "vel_int_x",    "vel_int_y",   "vel_int_z",
          "veld_lpf_x",    "veld_lpf_y",     "veld_lpf_z"};
}

template <typename T>
QuadInput<T> Px4MulticopterT<T>::control_law(const QuadState<T>& s, double dt,
                                             const EulerTrig<T>& roll_pitch_trig,
                                             const QuadReferenceSample& r) {
  using std::asin;
  using std::cos;
  using std::sin;
  using std::sqrt;
  const std::array<T, kGains>& g = g_;
  const T& hover = g[kThrustHover];
  const T tilt_max = g[kTiltMax] * kDegToRad;
  heading_.at(r.psi.value);
  const double spsi_d = heading_.sin(), cpsi_d = heading_.cos();
  // The yaw-torque corner is a parameter (no derivative), lane by lane for candidates in lanes.
  const T w_yaw = lanewise_constant(g[kYawTorqueCutoff], [](double hz) { return kTwoPi * hz; });
  if (dt != alpha_dt_) {  // the filters' steps for this period, once
    alpha_dt_ = dt;
    a_dterm_ = 1.0 - std::exp(-w_dterm_ * dt);
    a_veld_ = 1.0 - std::exp(-w_veld_ * dt);
    a_yaw_ = lanewise_constant(w_yaw, [dt](double w) { return 1.0 - std::exp(-w * dt); });
  }

  // --- Velocity derivative (MPC_VELD_LP) and the position and velocity loops ---
  std::array<T, 3> vel_dot;
  for (int j = 0; j < 3; ++j)
    vel_dot[j] = filtered_derivative(s[idx::vx + j], veld_[j], w_veld_, a_veld_, dt, rate_[10 + j]);
  const SignalSample* ref[3] = {&r.x, &r.y, &r.z};
  std::array<T, 3> vel_err{}, acc{};
  const bool position_mode = !ref_.attitude_mode;
  const int first_axis = position_mode ? 0 : 2;
  for (int j = first_axis; j < 3; ++j) {
    const T& kp_pos = j < 2 ? g[kXyP] : g[kZP];
    const T v_sp = ref[j]->rate + kp_pos * (ref[j]->value - s[idx::x + j]);
    vel_err[j] = v_sp;
  }
  if (position_mode) {  // MPC_XY_VEL_MAX on the horizontal speed set-point
    const T n2 = vel_err[0] * vel_err[0] + vel_err[1] * vel_err[1];
    if (any_lane(n2 > T(kXyVelocityMax * kXyVelocityMax))) {
      const T scale =
          select(n2 > T(kXyVelocityMax * kXyVelocityMax), T(kXyVelocityMax / sqrt(n2)), T(1.0));
      vel_err[0] *= scale;
      vel_err[1] *= scale;
    }
  }
  vel_err[2] = clamp_value(vel_err[2], -kDescentMax, kClimbMax);
  for (int j = first_axis; j < 3; ++j) {
    vel_err[j] =
        this->pass(static_cast<LoopPoint>(static_cast<int>(LoopPoint::kVx) + j), vel_err[j]);
    vel_err[j] -= s[idx::vx + j];
    const T &kp = j < 2 ? g[kXyVelP] : g[kZVelP], &kd = j < 2 ? g[kXyVelD] : g[kZVelD];
    acc[j] = ref[j]->accel + kp * vel_err[j] + vel_int_[j] - kd * vel_dot[j];
  }
  if (position_mode) {
    acc[0] = this->pass(LoopPoint::kUx, acc[0]);
    acc[1] = this->pass(LoopPoint::kUy, acc[1]);
  }

  // --- Thrust vector: body z from the horizontal acceleration and gravity (MPC_ACC_DECOUPLE),
  // tilt-limited, collective from the hover thrust; vertical thrust first, then what is left
  // for the horizontal within MPC_THR_XY_MARG ---
  std::array<T, 3> thr;
  T bz_x, bz_y, bz_z;
  if (position_mode) {
    const T h2 = acc[0] * acc[0] + acc[1] * acc[1];
    const T n = sqrt(h2 + kGravity * kGravity);
    bz_x = acc[0] / n, bz_y = acc[1] / n, bz_z = kGravity / n;
    const T cos_max = cos(tilt_max);
    const auto limited = bz_z < cos_max;
    if (any_lane(limited)) {
      const T sin_max = sin(tilt_max);
      const T k = sin_max / sqrt(max_of(h2, T(1e-30)));
      bz_x = select(limited, T(acc[0] * k), bz_x);
      bz_y = select(limited, T(acc[1] * k), bz_y);
      bz_z = select(limited, cos_max, bz_z);
    }
  } else {  // attitude mode: the reference's roll and pitch at the reference heading
    const EulerTrig<T> d(T(r.phi.value), T(r.theta.value), T(r.psi.value));
    const ThrustDirectionT<T> b = d.thrust_direction();
    bz_x = b.x, bz_y = b.y, bz_z = b.z;
  }
  const T collective = max_of(T(hover * (1.0 + acc[2] / kGravity) / bz_z), T(kThrustMin));
  thr = {bz_x * collective, bz_y * collective, bz_z * collective};
  // Vertical anti-windup: no integration further into a thrust limit.
  const auto at_min = thr[2] <= T(kThrustMin) && vel_err[2] <= T(0.0);
  const auto at_max = thr[2] >= T(kThrustMax) && vel_err[2] >= T(0.0);
  zero_where(vel_err[2], at_min || at_max);
  const T xy2 = thr[0] * thr[0] + thr[1] * thr[1];
  const T margin2 = min_of(xy2, T(kThrustXyMargin * kThrustXyMargin));
  thr[2] = min_of(thr[2], T(sqrt(kThrustMax * kThrustMax - margin2)));
  const T xy_max2 = max_of(T(kThrustMax * kThrustMax - thr[2] * thr[2]), T(0.0));
  if (position_mode) {
    const auto over = xy2 > xy_max2;
    if (any_lane(over)) {
      const T k = sqrt(xy_max2 / max_of(xy2, T(1e-30)));
      thr[0] = select(over, T(thr[0] * k), thr[0]);
      thr[1] = select(over, T(thr[1] * k), thr[1]);
    }
    // Tracking anti-windup on x, y: the acceleration the limited thrust produces.
    const T to_acc = kGravity / hover;
    const T ax = thr[0] * to_acc, ay = thr[1] * to_acc;
    const auto cut = acc[0] * acc[0] + acc[1] * acc[1] > ax * ax + ay * ay;
    const T arw = 2.0 / g[kXyVelP];
    vel_err[0] -= arw * (acc[0] - select(cut, ax, acc[0]));
    vel_err[1] -= arw * (acc[1] - select(cut, ay, acc[1]));
  }
  for (int j = first_axis; j < 3; ++j) {
    const T& ki = j < 2 ? g[kXyVelI] : g[kZVelI];
    rate_[7 + j] = ki * vel_err[j];
    if (dt > 0.0) vel_int_[j] += rate_[7 + j] * dt;
  }
  if (dt > 0.0) vel_int_[2] = clamp_value(vel_int_[2], -kGravity, kGravity);
  for (int j = 0; j < first_axis; ++j) rate_[7 + j] = T(0.0);

  // --- Attitude set-point: body z along the thrust, x from the heading (bodyzToAttitude) ---
  const T thrust_norm = sqrt(thr[0] * thr[0] + thr[1] * thr[1] + thr[2] * thr[2]);
  const T b3[3] = {thr[0] / thrust_norm, thr[1] / thrust_norm, thr[2] / thrust_norm};
  T b1[3] = {cpsi_d * b3[2], spsi_d * b3[2], -spsi_d * b3[1] - cpsi_d * b3[0]};
  const T b1n = sqrt(b1[0] * b1[0] + b1[1] * b1[1] + b1[2] * b1[2]);
  for (T& c : b1) c /= b1n;
  const T b2[3] = {b3[1] * b1[2] - b3[2] * b1[1], b3[2] * b1[0] - b3[0] * b1[2],
                   b3[0] * b1[1] - b3[1] * b1[0]};
  const T* Rd[3] = {b1, b2, b3};  // columns of the desired attitude
  this->theta_d_ = asin(clamp_value(T(-b1[2]), -1.0, 1.0));
  this->phi_d_ = asin(clamp_value(T(b2[2] / sqrt(b2[2] * b2[2] + b3[2] * b3[2])), -1.0, 1.0));

  // --- Attitude control (AttitudeControl): the error quaternion of R^T Rd, its reduced (tilt)
  // part first, the yaw part scaled by MC_YAW_WEIGHT ---
  EulerTrig<T> trig = roll_pitch_trig;
  sin_cos(s[idx::psi], trig.spsi, trig.cpsi);
  const T R[3][3] = {
      {trig.cpsi * trig.cth, trig.cpsi * trig.sth * trig.sphi - trig.spsi * trig.cphi,
       trig.cpsi * trig.sth * trig.cphi + trig.spsi * trig.sphi},
      {trig.spsi * trig.cth, trig.spsi * trig.sth * trig.sphi + trig.cpsi * trig.cphi,
       trig.spsi * trig.sth * trig.cphi - trig.cpsi * trig.sphi},
      {-trig.sth, trig.cth * trig.sphi, trig.cth * trig.cphi}};
  T Re[3][3];  // R^T Rd
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      Re[i][j] = R[0][i] * Rd[j][0] + R[1][i] * Rd[j][1] + R[2][i] * Rd[j][2];
  const T trace = Re[0][0] + Re[1][1] + Re[2][2];
  const T qw = 0.5 * sqrt(max_of(T(1.0 + trace), T(1e-12)));
  const T inv4w = 0.25 / qw;
  const T qx = (Re[2][1] - Re[1][2]) * inv4w, qy = (Re[0][2] - Re[2][0]) * inv4w,
          qz = (Re[1][0] - Re[0][1]) * inv4w;
  // The shortest rotation from the body z to the desired one, in the body frame.
  const T c3z1 = max_of(T(1.0 + Re[2][2]), T(1e-9));
  const T inv_n = 1.0 / sqrt(2.0 * c3z1);
  const T ra = c3z1 * inv_n, rb = -Re[1][2] * inv_n, rc = Re[0][2] * inv_n;
  // What is left of the error after it: a rotation about z by 2h.
  T mw = ra * qw + rb * qx + rc * qy;
  T mz = ra * qz - rb * qy + rc * qx;
  const auto flip = mw < T(0.0);
  mw = select(flip, T(-mw), mw);
  mz = select(flip, T(-mz), mz);
  const T h = asin(clamp_value(T(mz / sqrt(mw * mw + mz * mz)), -1.0, 1.0));
  const T& yaw_weight = g[kYawWeight];
  const T wh = yaw_weight * h;
  const T cw = cos(wh), sw = sin(wh);
  const T e[3] = {2.0 * (rb * cw + rc * sw), 2.0 * (rc * cw - rb * sw), 2.0 * ra * sw};
  const auto yaw_weighted = yaw_weight > T(1e-4);
  const T yaw_p =
      select(yaw_weighted, T(g[kYawP] / select(yaw_weighted, yaw_weight, T(1.0))), g[kYawP]);
  const T att_p[3] = {g[kRollP], g[kPitchP], yaw_p};
  const T rate_max[3] = {g[kRollRateMax] * kDegToRad, g[kPitchRateMax] * kDegToRad,
                         g[kYawRateMax] * kDegToRad};
  std::array<T, 3> rate_sp;
  for (int j = 0; j < 3; ++j)
    rate_sp[j] = this->pass(
        static_cast<LoopPoint>(static_cast<int>(LoopPoint::kRateP) + j),
        clamp_to(T(e[j] * att_p[j] + R[2][j] * r.psi.rate), T(-rate_max[j]), rate_max[j]));

  // --- Rate control (RateControl): P and I on the rate error, D on the filtered angular
  // acceleration, the integrator limited and faded for large errors ---
  std::array<T, 3> torque;
  const T int_lim[3] = {g[kRollIntLim], g[kPitchIntLim], g[kYawIntLim]};
  for (int j = 0; j < 3; ++j) {
    const T& omega = s[idx::p + j];
    const T accel = filtered_derivative(omega, dterm_[j], w_dterm_, a_dterm_, dt, rate_[3 + j]);
    const T err = rate_sp[j] - omega;
    torque[j] = g[3 * j] * err + rate_int_[j] - g[3 * j + 2] * accel;
    const T fade = err * (1.0 / kIntegratorFadeRadS);
    const T i_factor = max_of(T(1.0 - fade * fade), T(0.0));
    rate_[j] = i_factor * g[3 * j + 1] * err;
    if (dt > 0.0)
      rate_int_[j] = clamp_to(T(rate_int_[j] + rate_[j] * dt), T(-int_lim[j]), int_lim[j]);
  }
  // MC_YAW_TQ_CUTOFF: a first-order low-pass on the yaw torque (0: none).
  const auto yaw_filtered = w_yaw > T(0.0);
  rate_[6] = select(yaw_filtered, T(w_yaw * (torque[2] - yaw_torque_)), T(0.0));
  if (dt > 0.0)
    yaw_torque_ =
        select(yaw_filtered, T(yaw_torque_ + a_yaw_ * (torque[2] - yaw_torque_)), yaw_torque_);
  torque[2] = select(yaw_filtered, yaw_torque_, torque[2]);

  // --- Normalized thrust and torques in physical units, through the loop points ---
  VirtualInputs<T>& u = this->u_;
  u.U1 = this->pass(LoopPoint::kU1, T(thrust_norm * norm_.thrust_n));
  u.U2 = this->pass(LoopPoint::kU2, T(torque[0] * (norm_.roll_torque_nm / arm_m_)));
  u.U3 = this->pass(LoopPoint::kU3, T(torque[1] * (norm_.pitch_torque_nm / arm_m_)));
  u.U4 = this->pass(LoopPoint::kU4, T(torque[2] * norm_.yaw_torque_nm));
  return this->drive_rotors(s);
}

QUADTUNE_INSTANTIATE_QUADROTOR_LAW(Px4MulticopterT)

}  // namespace quadtune
