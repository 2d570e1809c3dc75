// One run of a single-state adaptive example (mrac-*, rotor-asmc) through the same closed loop,
// failure handling and trajectory logging as the quadrotor missions.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "quadtune/metrics/tracking_metrics.hpp"
#include "quadtune/model/scalar_plants.hpp"
#include "quadtune/reference/scenario.hpp"
#include "quadtune/sim/closed_loop.hpp"
#include "quadtune/sim/quadrotor_run.hpp"
#include "quadtune/sim/trajectory.hpp"

namespace quadtune {

struct TrackingRun {
  RunStatus status;
  TrackingMetrics metrics;
  double final_state = 0.0;
  Trajectory trajectory;
  std::vector<Estimate> estimates;
};

// Controller: reset, update, tracked_reference(), command_reference(t), estimate_*().
// `state_name` labels the trajectory column of the plant state ("y", "w").
template <typename Plant, typename Controller>
TrackingRun simulate_tracking(const Plant& plant, Controller& controller, const Scenario& s,
                              double initial_state, const std::string& state_name,
                              const SimulationOptions& opt) {
  TrackingRun run;
  run.trajectory.stream_to(opt.trajectory_sink);
  ScalarState x(initial_state);
  const auto names = controller.estimate_names();
  if (opt.log_every_steps > 0) {
    std::vector<std::string> cols = {"t", state_name, state_name + "_ref", "r", "u"};
    for (const std::string& n : names) cols.push_back(n + "_hat");
    run.trajectory.set_columns(
        std::move(cols),
        static_cast<size_t>(std::lround(s.duration_s / opt.dt_s) / opt.log_every_steps));
  }
  std::vector<double> row(5 + names.size());
  long sample = 0;
  controller.reset(0.0, x);
  auto observe = [&](double t, const ScalarState& y, const ScalarState& u,
                     double dt) -> FailureKind {
    const double e = y[0] - controller.tracked_reference();
    run.metrics.add(t, e, u[0], dt);
    if (opt.log_every_steps > 0 && (sample % opt.log_every_steps == 0 || dt == 0.0)) {
      row[0] = t;
      row[1] = y[0];
      row[2] = controller.tracked_reference();
      row[3] = controller.command_reference(t);
      row[4] = u[0];
      const auto est = controller.estimate_values();
      for (size_t i = 0; i < names.size(); ++i) row[5 + i] = est[i];
      run.trajectory.add_row(row);
    }
    ++sample;
    return !(std::abs(e) <= opt.max_position_error_m) ? FailureKind::kPositionError
                                                      : FailureKind::kNone;
  };
  run.status = run_closed_loop(plant, controller, x, s.duration_s, opt, observe);
  run.trajectory.flush();
  run.final_state = x[0];
  run.estimates = collect_estimates(controller, plant, s.duration_s);
  return run;
}

}  // namespace quadtune
