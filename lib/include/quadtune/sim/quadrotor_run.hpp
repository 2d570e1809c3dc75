// One quadrotor mission: plant + controller + scenario → metrics, status, optional trajectory.
//
//   Scenario s = builtin_scenario("aerodrome").value();
//   QuadrotorPlant plant = make_plant(thesis_vehicle(), s);
//   CascadePid pid(thesis_vehicle(), s.reference, CascadePid::default_gains());
//   QuadrotorRun run = simulate_quadrotor(plant, pid, s, SimulationOptions{});
#pragma once

#include <array>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "quadtune/metrics/quadrotor_metrics.hpp"
#include "quadtune/reference/scenario.hpp"
#include "quadtune/sim/flight.hpp"
#include "quadtune/sim/trajectory.hpp"

namespace quadtune {

// A parameter estimate of an adaptive controller: its final value and the plant's true value.
struct Estimate {
  std::string name;
  double final_value = 0.0;
  double true_value = 0.0;
};

struct QuadrotorRun {
  RunStatus status;
  QuadrotorMetrics metrics;
  QuadState<double> final_state = QuadState<double>::Zero();
  Trajectory trajectory;  // empty unless SimulationOptions::log_every_steps > 0
  std::vector<Estimate> estimates;
};

// A controller's estimates at the end of a run, next to the plant's true values at t_end.
template <typename Controller, typename Plant>
std::vector<Estimate> collect_estimates(const Controller& c, const Plant& plant, double t_end) {
  const auto& names = c.estimate_names();
  const auto values = c.estimate_values();
  const auto truth = c.true_estimates(plant, t_end);
  std::vector<Estimate> out;
  for (size_t i = 0; i < names.size(); ++i) out.push_back({names[i], values[i], truth[i]});
  return out;
}

// Controllers may expose estimates: estimate_names(), estimate_values(), true_estimates(plant).
template <typename C>
concept HasEstimates = requires(const C& c) {
  c.estimate_names();
  c.estimate_values();
};

// Flies `controller` (double) through the one kernel (flight.hpp) with the SPEC §6 metrics,
// the trajectory when SimulationOptions::log_every_steps > 0, and the estimates of an
// adaptive law.
template <typename Controller>
QuadrotorRun simulate_quadrotor(const QuadrotorPlant& plant, Controller& controller,
                                const Scenario& scenario, const SimulationOptions& opt) {
  QuadrotorRun run;
  run.trajectory.stream_to(opt.trajectory_sink);
  MissionAccumulatorT<double> acc = mission_accumulator<double>(plant, scenario, true);
  const QuadReference& ref = scenario.reference;
  constexpr int kBase = 1 + kStateSize + 4 + 2 + 4 + kInputSize;
  int n_estimates = 0;
  if (opt.log_every_steps > 0) {
    std::vector<std::string> cols = {"t"};
    for (auto n : kStateNames) cols.emplace_back(n);
    for (auto n : {"x_ref", "y_ref", "z_ref", "psi_ref", "phi_d", "theta_d", "U1", "U2", "U3", "U4",
                   "V1", "V2", "V3", "V4"})
      cols.emplace_back(n);
    if constexpr (HasEstimates<Controller>) {
      for (const std::string& e : controller.estimate_names()) cols.push_back(e + "_hat");
      n_estimates = static_cast<int>(controller.estimate_names().size());
    }
    const long steps = std::lround(scenario.duration_s / opt.dt_s);
    run.trajectory.set_columns(std::move(cols), static_cast<size_t>(steps / opt.log_every_steps));
  }
  std::vector<double> row(static_cast<size_t>(kBase + n_estimates));
  long sample = 0;
  auto log = [&](double t, const QuadState<double>& s, const QuadInput<double>& u, double dt) {
    if (opt.log_every_steps > 0 && (sample % opt.log_every_steps == 0 || dt == 0.0)) {
      size_t c = 0;
      row[c++] = t;
      for (int i = 0; i < kStateSize; ++i) row[c++] = s[i];
      row[c++] = ref.x.at(t).value;
      row[c++] = ref.y.at(t).value;
      row[c++] = ref.z.at(t).value;
      row[c++] = ref.psi.at(t).value;
      row[c++] = controller.desired_roll();
      row[c++] = controller.desired_pitch();
      const VirtualInputs<double>& v = controller.virtual_inputs();
      for (double w : {v.U1, v.U2, v.U3, v.U4}) row[c++] = w;
      for (int i = 0; i < kInputSize; ++i) row[c++] = u[i];
      if constexpr (HasEstimates<Controller>) {
        const auto& est = controller.estimate_values();
        for (int i = 0; i < n_estimates; ++i) row[c++] = est[i];
      }
      run.trajectory.add_row(row);
    }
    ++sample;
  };
  run.status = fly(plant, controller, scenario, opt, acc, run.final_state, log);
  run.trajectory.flush();
  run.metrics = acc.metrics();
  if constexpr (HasEstimates<Controller>)
    run.estimates = collect_estimates(controller, plant, scenario.duration_s);
  return run;
}

}  // namespace quadtune
