// A test-only law: the thesis cascade with its integrators removed (PD on x, y, z, roll, pitch
// and yaw; otherwise as the cascade PID of SPEC §4.1). It exists to show what a law costs: this
// header, its source and one entry in QuadrotorLaws (quadrotor_laws.hpp). Built into the
// library and tools only with -DQUADTUNE_TEST_LAW=ON (the asan preset); tests/test_law_test.cpp
// flies, tunes, linearizes and lists it.
//
// Gains: x.kp x.kd, y.*, z.*, roll.*, pitch.*, yaw.*; the thesis PID's Table 3.3 values.
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "quadtune/control/attitude_command.hpp"
#include "quadtune/control/law_entry.hpp"
#include "quadtune/control/laws/cascade_pid.hpp"
#include "quadtune/control/named_gains.hpp"
#include "quadtune/control/quadrotor_controller.hpp"
#include "quadtune/model/kinematics.hpp"
#include "quadtune/reference/scenario.hpp"

namespace quadtune {

// u = kp e + kd ė, clamped to [lower, upper].
template <typename T>
struct PdLoopT {
  T kp{0.0}, kd{0.0};
  double lower = -1e300, upper = 1e300;
  T update(const T& e, const T& e_rate) const {
    return clamp_value(T(kp * e + kd * e_rate), lower, upper);
  }
};

template <typename T>
class CascadePdT : public QuadrotorLawT<CascadePdT<T>, T> {
  friend class QuadrotorLawT<CascadePdT<T>, T>;

 public:
  using QuadrotorLawT<CascadePdT<T>, T>::update;
  static constexpr int kGains = 12;  // kp, kd of each Loop, in Loop order
  static NamedGains default_gains();

  CascadePdT(const VehicleParams& v, const QuadReference& r, const std::array<T, kGains>& gains,
             CascadePidOptions options = {});
  CascadePdT(const VehicleParams& v, const QuadReference& r, const NamedGains& gains,
             CascadePidOptions options = {})
      : CascadePdT(v, r, CascadePdT::gains_from(gains), options) {}

  void reset(double, const QuadState<T>&) {}

  // No loop states: the closed loop is the plant's 16.
  static constexpr int kContinuousStates = 0;
  std::vector<T> loop_state() const { return {}; }
  void set_loop_state(const std::vector<T>&) {}
  std::vector<T> loop_state_rate() const { return {}; }
  static std::vector<std::string> loop_state_names() { return {}; }

 private:
  enum Loop { kX, kY, kZ, kRoll, kPitch, kYaw, kLoops };
  QuadInput<T> control_law(const QuadState<T>& x, double dt, const EulerTrig<T>& trig,
                           const QuadReferenceSample& r);

  const QuadReference& ref_;
  double weight_;  // m g [N] of the nominal vehicle
  double sin_max_tilt_;
  std::array<PdLoopT<T>, kLoops> loop_;
  HeadingTrig heading_;
};

// Its entry in the list of laws (quadrotor_laws.hpp): the PID's options.
struct CascadePdLaw : QuadrotorLawEntry<CascadePdT, "pd", "cascade-pd", "aerodrome"> {
  static CascadePidOptions options(const auto& c) { return with_drive(c.pid, c.drive); }
};

}  // namespace quadtune
