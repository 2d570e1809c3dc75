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
  NamedGains g = default_gains(m.controller.kind, m.scenario.kind);
  for (const auto& [name, value] : m.gains) g.set(name, value);
  return g;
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
  const NamedGains gains = mission_gains(m);
  const Scenario& s = m.scenario;
  if (s.kind == ScenarioKind::kMrac) {
    const FirstOrderPlant plant;  // ẏ = y + 3u (SPEC §4.4)
    Mrac c(s.scalar_reference, gains);
    return simulate_tracking(plant, c, s, 0.0, "y", m.simulation);
  }
  const RotorPlant plant{make_plant(m.vehicle, s).params.motor};
  RotorAsmcOptions o;
  o.nominal = m.vehicle.motor;
  RotorAsmc c(s.scalar_reference, gains, o);
  const double w0 = s.initial.rotor_speed_rad_s.value_or(s.scalar_reference.at(0.0).value);
  return simulate_tracking(plant, c, s, w0, "w", m.simulation);
}

template QuadrotorRun simulate_quadrotor(const QuadrotorPlant&, CascadePid&, const Scenario&,
                                         const SimulationOptions&);
template QuadrotorRun simulate_quadrotor(const QuadrotorPlant&, Backstepping&, const Scenario&,
                                         const SimulationOptions&);
template QuadrotorRun simulate_quadrotor(const QuadrotorPlant&, AdaptiveBackstepping&,
                                         const Scenario&, const SimulationOptions&);

}  // namespace quadtune
