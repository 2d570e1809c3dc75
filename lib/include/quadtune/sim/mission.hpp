// A mission: everything one quadrotor simulation needs, as plain data, and the one function
// that flies it with the chosen controller. Tools build a Mission from JSON (io/config.hpp).
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "quadtune/control/laws/adaptive_backstepping.hpp"
#include "quadtune/control/laws/backstepping.hpp"
#include "quadtune/control/laws/cascade_pid.hpp"
#include "quadtune/control/mrac.hpp"
#include "quadtune/control/named_gains.hpp"
#include "quadtune/control/registry.hpp"
#include "quadtune/control/rotor_asmc.hpp"
#include "quadtune/reference/scenario.hpp"
#include "quadtune/sim/options.hpp"
#include "quadtune/sim/quadrotor_run.hpp"
#include "quadtune/sim/tracking_run.hpp"

namespace quadtune {

struct Mission {
  VehicleParams vehicle = thesis_vehicle();  // the controller's nominal model and plant basis
  ControllerConfig controller;
  std::vector<std::pair<std::string, double>> gains;  // overrides of the default gains
  Scenario scenario;
  SimulationOptions simulation;
};

// The controller's default gains with their names and tuner bounds (the registry's, for the law
// the controller flies on that kind of scenario: control/registry.hpp).
NamedGains default_gains(ControllerKind kind, ScenarioKind scenario = ScenarioKind::kQuadrotor);

// The name of the control law flown: cascade-pid, backstepping, adaptive-backstepping, mrac,
// rotor-asmc.
std::string_view law_name(ControllerKind kind, ScenarioKind scenario);

// Defaults with the mission's overrides applied (names must exist: checked at the edge).
NamedGains mission_gains(const Mission& m);

// The plant a quadrotor mission flies: the scenario's perturbation of m.vehicle, with the
// controller's choice of ideal rotors.
QuadrotorPlant mission_plant(const Mission& m);

// Flies a quadrotor mission. The plant is the scenario's perturbation of m.vehicle.
QuadrotorRun run_mission(const Mission& m);

// Runs a single-state example (mrac-*, rotor-asmc) with its adaptive law.
TrackingRun run_tracking_mission(const Mission& m);

}  // namespace quadtune
