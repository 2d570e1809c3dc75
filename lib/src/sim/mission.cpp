#include "quadtune/sim/mission.hpp"

#include <cassert>

namespace quadtune {

std::string_view law_name(ControllerKind kind, ScenarioKind scenario) {
  return law_of(kind, scenario).name;
}

NamedGains default_gains(ControllerKind kind, ScenarioKind scenario) {
  return law_of(kind, scenario).default_gains();
}

NamedGains mission_gains(const Mission& m) {
  const LawEntry& law = law_of(m.controller.kind, m.scenario.kind);
  NamedGains g = law.default_gains();
  if (law.gains_for_vehicle) g = law.gains_for_vehicle(std::move(g), m.vehicle);
  if (m.gains.empty()) return g;
  // A parameter the tuner holds (equal bounds) stays held, at the value given.
  std::vector<GainSpec> specs = g.specs();
  for (const auto& [name, value] : m.gains)
    for (GainSpec& s : specs)
      if (s.name == name) {
        if (s.lower == s.upper) s.lower = s.upper = value;
        s.value = value;
      }
  return NamedGains(std::move(specs));
}

QuadrotorPlant mission_plant(const Mission& m) {
  QuadrotorPlant p = make_plant(m.vehicle, m.scenario);
  p.ideal_rotors = m.controller.drive.ideal_rotors;
  return p;
}

QuadrotorRun run_mission(const Mission& m) {
  assert(m.scenario.kind == ScenarioKind::kQuadrotor && "use run_tracking_mission");
  const QuadrotorPlant plant = mission_plant(m);
  return with_quadrotor_law(
      m.controller, m.vehicle, m.scenario.reference, mission_gains(m),
      [&](auto& law) { return simulate_quadrotor(plant, law, m.scenario, m.simulation); });
}

TrackingRun run_tracking_mission(const Mission& m) {
  assert(m.scenario.kind != ScenarioKind::kQuadrotor && "use run_mission");
  return with_tracking_law(m.scenario, m.vehicle, mission_gains(m),
                           [&](const auto& plant, auto& law, double x0, const char* state_name) {
                             return simulate_tracking(plant, law, m.scenario, x0, state_name,
                                                      m.simulation);
                           });
}

}  // namespace quadtune
