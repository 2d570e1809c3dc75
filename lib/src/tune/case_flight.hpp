// One tuning case — a scenario on one plant — flown at a gain set, for any scalar (internal).
// The cascade PID runs here in double or ceres::Jet; the other controllers run through
// run_mission in double.
#pragma once

#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include "quadtune/control/cascade_pid.hpp"
#include "quadtune/model/trim.hpp"
#include "quadtune/sim/closed_loop.hpp"
#include "quadtune/sim/mission.hpp"
#include "quadtune/tune/cost_terms.hpp"
#include "quadtune/tune/gain_problem.hpp"

namespace quadtune {

// The constraint quantities, in the order of constraint_quantities().
inline constexpr int kQuantities = 5;

template <typename T>
struct CaseFlight {
  RunStatus status;
  CostTerms<T> terms;
  T final_position_error_m = T(0.0);
  std::vector<T> residuals;  // rows × per_row when asked
};

// The quantities (max tilt, saturation, final error, position RMS, yaw RMS) of a flight.
template <typename T>
std::array<T, kQuantities> flight_quantities(const CaseFlight<T>& f) {
  using std::sqrt;
  const T pos_rms = value_of(f.terms.position_ise) > 0.0 ? sqrt(f.terms.position_ise) : T(0.0);
  const T yaw_rms = value_of(f.terms.yaw_ise) > 0.0 ? sqrt(f.terms.yaw_ise) : T(0.0);
  return {f.terms.max_tilt_deg, T(f.terms.saturation), f.final_position_error_m, pos_rms, yaw_rms};
}

// Fills the residual rows from `first_unflown` on with the failure value.
template <typename T>
void fill_failed_rows(std::vector<T>& r, int first_unflown, const ResidualLayout& L) {
  for (int k = first_unflown; k < L.rows; ++k)
    for (int c = 0; c < L.per_row; ++c)
      r[k * L.per_row + c] = T(c + 1 < L.per_row ? L.position_scale * L.failed_position_error_m
                                                 : L.yaw_scale * std::numbers::pi);
}

// The cascade PID of mission m (its scenario already perturbed) with gains g.
template <typename T>
CaseFlight<T> fly_pid(const Mission& m, const std::array<T, CascadePid::kGains>& g,
                      const ResidualLayout* layout) {
  CaseFlight<T> out;
  const Scenario& s = m.scenario;
  QuadrotorPlant plant = make_plant(m.vehicle, s);
  plant.ideal_rotors = m.controller.drive.ideal_rotors;
  const CascadePidOptions o = pid_options(m.controller);
  CascadePidT<T> pid(m.vehicle, s.reference, g, o);
  QuadState<T> x = initial_state(plant, s).cast<T>();
  const HoverTrim trim = hover_trim(plant.params, plant.mass.at(0.0));
  const bool volts = !plant.ideal_rotors;
  CostTermsAccumulator<T> acc(
      s.reference, volts ? trim.voltage : trim.rotor_speed_rad_s,
      volts ? plant.params.motor.max_voltage : max_rotor_speed(plant.params.motor));
  const SimulationOptions& opt = m.simulation;
  const double max_att = opt.max_attitude_deg * std::numbers::pi / 180.0;
  if (layout) out.residuals.assign(static_cast<size_t>(layout->rows * layout->per_row), T(0.0));
  long step = 0;
  int row = 0;
  pid.reset(0.0, x);
  auto observe = [&](double t, const QuadState<T>& st, const QuadInput<T>& u,
                     double dt) -> FailureKind {
    acc.add(t, st, u, dt);
    if (layout && dt > 0.0 && step % layout->every_steps == 0 && row < layout->rows) {
      const QuadReference& ref = s.reference;
      T* r = &out.residuals[static_cast<size_t>(row * layout->per_row)];
      int c = 0;
      if (!ref.attitude_mode) {
        r[c++] = T(layout->position_scale) * (st[idx::x] - T(ref.x.value(t)));
        r[c++] = T(layout->position_scale) * (st[idx::y] - T(ref.y.value(t)));
      }
      r[c++] = T(layout->position_scale) * (st[idx::z] - T(ref.z.value(t)));
      r[c++] = T(layout->yaw_scale) * wrap_angle(st[idx::psi] - T(ref.psi.value(t)));
      ++row;
    }
    ++step;
    if (std::abs(value_of(st[idx::phi])) >= max_att ||
        std::abs(value_of(st[idx::theta])) >= max_att)
      return FailureKind::kAttitudeLimit;
    if (acc.last_position_error_m() > opt.max_position_error_m) return FailureKind::kPositionError;
    return FailureKind::kNone;
  };
  out.status = run_closed_loop(plant, pid, x, s.duration_s, opt, observe);
  out.terms = acc.terms();
  out.final_position_error_m = acc.last_position_error();
  if (layout && out.status.failed) fill_failed_rows(out.residuals, row, *layout);
  return out;
}

}  // namespace quadtune
