// PX4's multicopter cascade, as PX4-Autopilot's code structures it (read, not copied:
// src/lib/rate_control/rate_control.cpp, src/modules/mc_att_control/AttitudeControl/
// AttitudeControl.cpp, src/modules/mc_pos_control/PositionControl/PositionControl.cpp and
// src/modules/control_allocator's pseudo-inverse normalization; parameter defaults and ranges
// from mc_rate_control_params.yaml, mc_att_control_params.c and
// multicopter_position_control_{gain,limits}_params.yaml, PX4 v1.14–v1.15):
//
//   position P → velocity PID [m/s²] → thrust vector, tilt limit, hover thrust → quaternion
//   attitude P with yaw weight → rate limits → body-rate PID (D on the filtered angular
//   acceleration, integrator limit and i-factor) → normalized torque and thrust → allocation.
//
// It is written in quadtune's frames (z up, body z along the thrust; PX4's are NED/FRD): every
// step is a vector equation, so the law is the same. Normalized torque and thrust are PX4's:
// 1 is what its allocator's normalized mix gives for the airframe's effectiveness, taken here
// from the vehicle's own rotor positions, thrust and moment coefficients (a correctly configured
// CA_ROTORn_* and THR_MDL_FAC); the shared rotor drive then inverts the same effectiveness.
//
// Gains carry PX4's parameter names and units. Those the tuner moves: the rate P, I, D, the
// attitude P, MPC_XY_P, MPC_Z_P and the velocity PIDs; the rest (integrator limits, rate limits,
// yaw weight, yaw-torque filter, hover thrust, tilt limit) are parameters with equal bounds, which
// the tuner leaves alone (GainProblem). MPC_THR_HOVER is the vehicle's own hover thrust, what
// PX4's hover-thrust estimator converges to. PX4 defaults not carried as gains: MC_*RATE_FF 0,
// MC_*RATE_K 1, MPC_THR_MIN 0.12, MPC_THR_MAX 1, MPC_THR_XY_MARG 0.3, MPC_XY_VEL_MAX 12 m/s,
// MPC_Z_VEL_MAX_UP 3 m/s, MPC_Z_VEL_MAX_DN 1.5 m/s, MPC_VELD_LP 5 Hz, MPC_ACC_DECOUPLE 1.
//
// Loops run every controller tick; the position and velocity estimates they read are held at
// the vehicle's estimate rate (sim/sensed_law.hpp). The D term differentiates the gyro-filtered
// rate through the vehicle's D-term low-pass (IMU_DGYRO_CUTOFF; PX4's default, 30 Hz
// second-order ≈ 21.2 Hz first-order, where the vehicle has none), as PX4 does: this law takes
// the D-term filter from the sensing chain (kOwnsDtermFilter).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "quadtune/control/attitude_command.hpp"
#include "quadtune/control/law_entry.hpp"
#include "quadtune/control/named_gains.hpp"
#include "quadtune/control/quadrotor_controller.hpp"
#include "quadtune/model/kinematics.hpp"
#include "quadtune/reference/scenario.hpp"

namespace quadtune {

struct Px4Options {
  RotorDriveOptions drive;
};

// Normalized torque and thrust in physical units, for the vehicle's effectiveness: what PX4's
// allocator delivers for a normalized command of 1 on each axis.
struct Px4Normalization {
  double roll_torque_nm = 0.0, pitch_torque_nm = 0.0, yaw_torque_nm = 0.0;
  double thrust_n = 0.0;
  explicit Px4Normalization(const VehicleParams& v);
};

template <typename T>
class Px4MulticopterT : public QuadrotorLawT<Px4MulticopterT<T>, T> {
  friend class QuadrotorLawT<Px4MulticopterT<T>, T>;

 public:
  using QuadrotorLawT<Px4MulticopterT<T>, T>::update;
  static constexpr int kGains = 30;  // default_gains() order
  static constexpr bool kOwnsDtermFilter = true;
  // Its loops also break inside the cascade: at the rate set-points (the attitude loops, the
  // rate loops closed) and at the velocity set-points (the position loops).
  static constexpr bool kInnerLoopPoints = true;
  // PX4's defaults (values, tuner bounds within PX4's documented ranges, units).
  static NamedGains default_gains();

  Px4MulticopterT(const VehicleParams& nominal, const QuadReference& reference,
                  const NamedGains& gains, Px4Options options = {})
      : Px4MulticopterT(nominal, reference, Px4MulticopterT::gains_from(gains), options) {}
  Px4MulticopterT(const VehicleParams& nominal, const QuadReference& reference,
                  const std::array<T, kGains>& gains, Px4Options options = {});

  void reset(double t0, const QuadState<T>& x0);

  // Loop states: rate integrators (3), D-term filters on p q r (3), the yaw-torque filter,
  // velocity integrators (3) and velocity-derivative filters (3).
  static constexpr int kContinuousStates = 13;
  std::vector<T> loop_state() const;
  void set_loop_state(const std::vector<T>& v);
  std::vector<T> loop_state_rate() const { return {rate_.begin(), rate_.end()}; }
  static std::vector<std::string> loop_state_names();

 private:
  QuadInput<T> control_law(const QuadState<T>& x, double dt, const EulerTrig<T>& trig,
                           const QuadReferenceSample& r);

  const QuadReference& ref_;
  std::array<T, kGains> g_;
  Px4Normalization norm_;
  double arm_m_;
  double w_dterm_, w_veld_;                                // filter corners [rad/s]
  double alpha_dt_ = -1.0, a_dterm_ = 0.0, a_veld_ = 0.0;  // their steps at dt
  T a_yaw_ = T(0.0);  // MC_YAW_TQ_CUTOFF's step at dt (each lane its own)
  std::array<T, 3> rate_int_{}, dterm_{}, vel_int_{}, veld_{};
  T yaw_torque_{0.0};
  std::array<T, kContinuousStates> rate_{};  // the states' time derivatives at the last update
  HeadingTrig heading_;
};
using Px4Multicopter = Px4MulticopterT<double>;

// A PX4 parameter's documented range (its parameter definitions' min and max; ±∞ where none
// is given), for the law's gains and the rate-controller scale MC_*RATE_K; nullopt for a name
// the law does not know.
struct Px4ParameterRange {
  double min, max;
};
std::optional<Px4ParameterRange> px4_parameter_range(std::string_view name);

// PX4's defaults on vehicle v: MPC_THR_HOVER its hover thrust (as the hover-thrust estimator
// finds it); every other parameter is PX4's.
NamedGains px4_gains_for(NamedGains g, const VehicleParams& v);

struct Px4Law : QuadrotorLawEntry<Px4MulticopterT, "px4", "px4-multicopter", "aerodrome"> {
  static constexpr std::string_view kTiltLimitGain = "MPC_TILTMAX_AIR";
  // Measured on the x500's default tuning (docs/px4.md): from PX4's defaults, which miss the
  // yaw phase-margin limit, AUGLAG over BOBYQA stalls at J 0.977 (1000 and 3000 evaluations,
  // aerodrome's position ITAE worse than the start); Ipopt on the Jet gradient converges to
  // 0.966 in 202, every scenario better.
  static constexpr std::string_view kDefaultOptimizer = "ipopt";
  static Px4Options options(const auto& c) { return with_drive(Px4Options{}, c.drive); }
  static NamedGains gains_for_vehicle(NamedGains g, const VehicleParams& v) {
    return px4_gains_for(std::move(g), v);
  }
};

}  // namespace quadtune
