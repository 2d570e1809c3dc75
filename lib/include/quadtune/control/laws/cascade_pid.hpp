// The thesis's cascade PID (SPEC §4.1, thesis 3.10–3.11, Table 3.3).
//
// Outer loop: PD(ID) on x and y gives the thrust-direction components ux, uy (dimensionless),
// PID on z gives the collective thrust U1 [N]. Desired roll and pitch follow from (3.5)
// (attitude_command.hpp). Inner loop: PD(ID) on φ, θ, ψ gives U2, U3 [N] and U4 [N m].
// Derivative terms use measured rates (ξ̇ and η̇ from Ω by 2.11); the inner loops differentiate
// only the measurement (φd, θd are internal set-points), ψ uses the reference's analytic rate.
// Every integrator has clamping anti-windup (pid_axis.hpp).
//
// Gains are named after Table 3.3's rows: x.kp x.ki x.kd, y.*, U1.* (altitude), U2.* (roll),
// U3.* (pitch), U4.* (yaw).
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "quadtune/control/attitude_command.hpp"
#include "quadtune/control/law_entry.hpp"
#include "quadtune/control/named_gains.hpp"
#include "quadtune/control/pid_axis.hpp"
#include "quadtune/control/quadrotor_controller.hpp"
#include "quadtune/model/kinematics.hpp"
#include "quadtune/reference/scenario.hpp"

namespace quadtune {

enum class GravityFeedforward {
  kNone,             // U1 = PID(z), as Table 3.3 is written
  kConstant,         // U1 = m g + PID(z)
  kTiltCompensated,  // U1 = (m g + PID(z)) / (cφ cθ)   (default)
};

struct CascadePidOptions {
  double max_tilt_deg = 35.0;  // limit on the commanded thrust-vector angle from vertical
  GravityFeedforward feedforward = GravityFeedforward::kTiltCompensated;
  RotorDriveOptions drive;
};

// Written for any scalar T (DESIGN principle 1): with T = ceres::Jet the gains carry derivatives
// and so does everything they touch, which gives exact gradients of a cost with respect to the
// gains. CascadePid is the double instance; instances: law_instances.hpp (its GradientJet has 18
// derivatives).
template <typename T>
class CascadePidT : public QuadrotorLawT<CascadePidT<T>, T> {
  friend class QuadrotorLawT<CascadePidT<T>, T>;

 public:
  using QuadrotorLawT<CascadePidT<T>, T>::update;
  static constexpr int kGains = 18;  // in default_gains() order: x, y, U1, U2, U3, U4 × kp ki kd
  // Table 3.3.
  static NamedGains default_gains();

  CascadePidT(const VehicleParams& nominal, const QuadReference& reference, const NamedGains& gains,
              CascadePidOptions options = {})
      : CascadePidT(nominal, reference, CascadePidT::gains_from(gains), options) {}
  CascadePidT(const VehicleParams& nominal, const QuadReference& reference,
              const std::array<T, kGains>& gains, CascadePidOptions options = {});

  // Resets integrators (call before a run).
  void reset(double t0, const QuadState<T>& x0);

  // Linearization (linear/closed_loop_model.hpp): the six integrators x, y, U1 … U4 as states,
  // and the errors they integrate at the last update (their time derivatives). update() with
  // dt = 0 gives the output at the integrators' current values.
  static constexpr int kIntegrators = 6;
  std::array<T, kIntegrators> integrals() const;
  void set_integrals(const std::array<T, kIntegrators>& v);
  std::array<T, kIntegrators> integrated_errors() const;

  // The loop-state interface every law shares (linear/closed_loop_model.hpp): its states (here
  // the integrators), their continuous-time derivative at the last update, their names; the
  // first kContinuousStates of them are states of the continuous-time model.
  static constexpr int kContinuousStates = kIntegrators;
  std::vector<T> loop_state() const {
    const auto a = integrals();
    return {a.begin(), a.end()};
  }
  void set_loop_state(const std::vector<T>& v) {
    set_integrals({v[0], v[1], v[2], v[3], v[4], v[5]});
  }
  std::vector<T> loop_state_rate() const {
    const auto a = integrated_errors();
    return {a.begin(), a.end()};
  }
  static std::vector<std::string> loop_state_names() {
    return {"int_x", "int_y", "int_z", "int_roll", "int_pitch", "int_yaw"};
  }

 private:
  QuadInput<T> control_law(const QuadState<T>& x, double dt, const EulerTrig<T>& trig,
                           const QuadReferenceSample& r);

  VehicleParams v_;
  const QuadReference& ref_;
  CascadePidOptions opt_;
  PidAxisT<T> x_, y_, z_, roll_, pitch_, yaw_;
  double sin_max_tilt_ = 0.0;
  HeadingTrig heading_;  // sin and cos of the desired heading ψd (3.5)
};
using CascadePid = CascadePidT<double>;

// Table 3.3's gains (values and tuner bounds) carried to vehicle v so that each loop's closed-loop
// dynamics are the thesis vehicle's: the altitude loop's by the mass ratio, roll and pitch by
// I/d (their output is a force acting at the arm), yaw by Iz; x and y (a thrust direction) as
// they are. The thesis vehicle's are Table 3.3's exactly.
NamedGains cascade_pid_gains_for(NamedGains thesis_gains, const VehicleParams& v);

// Its entry in the list of laws (quadrotor_laws.hpp).
struct CascadePidLaw : QuadrotorLawEntry<CascadePidT, "pid", "cascade-pid", "aerodrome"> {
  static CascadePidOptions options(const auto& c) { return with_drive(c.pid, c.drive); }
  static NamedGains gains_for_vehicle(NamedGains g, const VehicleParams& v) {
    return cascade_pid_gains_for(std::move(g), v);
  }
};

}  // namespace quadtune
