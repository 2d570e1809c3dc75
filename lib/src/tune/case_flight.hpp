// One tuning case — a scenario on one plant — flown at a gain set, for any scalar (internal):
// in double, or in ceres::Jet for exact gradients, for every quadrotor law.
#pragma once

#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include <span>

#include "quadtune/control/registry.hpp"
#include "quadtune/sim/flight.hpp"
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

// Mission m (its scenario already perturbed) flown by its law with `gains` (all of the law's
// gains in default_gains() order, as T) through the one kernel (sim/flight.hpp); residuals
// are sampled in flight when `layout` is given.
template <typename T>
CaseFlight<T> fly_case(const Mission& m, std::span<const T> gains, const ResidualLayout* layout) {
  CaseFlight<T> out;
  const Scenario& s = m.scenario;
  const QuadrotorPlant plant = mission_plant(m);
  MissionAccumulatorT<T> acc = mission_accumulator<T>(plant, s, false);
  if (layout) out.residuals.assign(static_cast<size_t>(layout->rows * layout->per_row), T(0.0));
  long step = 0;
  int row = 0;
  auto sample_residuals = [&](double t, const QuadState<T>& st, const QuadInput<T>&, double dt) {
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
  };
  QuadState<T> x;
  out.status = with_quadrotor_law<T>(m.controller, m.vehicle, s.reference, gains, [&](auto& law) {
    return fly(plant, law, s, m.simulation, acc, x, sample_residuals);
  });
  out.terms = acc.terms();
  out.final_position_error_m = acc.last_position_error();
  if (layout && out.status.failed) fill_failed_rows(out.residuals, row, *layout);
  return out;
}

}  // namespace quadtune
