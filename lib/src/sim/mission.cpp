#include "quadtune/sim/mission.hpp"

#include <cassert>

namespace quadtune {

std::string_view controller_name(ControllerKind k) {
  switch (k) {
    case ControllerKind::kPid:
      return "pid";
    case ControllerKind::kBackstepping:
      return "backstepping";
    case ControllerKind::kAdaptive:
      return "adaptive";
  }
  return "?";
}

bool parse_controller_name(std::string_view name, ControllerKind* out) {
  for (ControllerKind k :
       {ControllerKind::kPid, ControllerKind::kBackstepping, ControllerKind::kAdaptive}) {
    if (controller_name(k) == name) {
      *out = k;
      return true;
    }
  }
  return false;
}

std::string_view law_name(ControllerKind kind, ScenarioKind scenario) {
  if (scenario == ScenarioKind::kMrac) return "mrac";
  if (scenario == ScenarioKind::kRotor) return "rotor-asmc";
  switch (kind) {
    case ControllerKind::kPid:
      return "cascade-pid";
    case ControllerKind::kBackstepping:
      return "backstepping";
    case ControllerKind::kAdaptive:
      return "adaptive-backstepping";
  }
  return "?";
}

NamedGains default_gains(ControllerKind kind, ScenarioKind scenario) {
  if (scenario == ScenarioKind::kMrac) return Mrac::default_gains();
  if (scenario == ScenarioKind::kRotor) return RotorAsmc::default_gains();
  switch (kind) {
    case ControllerKind::kPid:
      return CascadePid::default_gains();
    case ControllerKind::kBackstepping:
      return Backstepping::default_gains();
    case ControllerKind::kAdaptive:
      return AdaptiveBackstepping::default_gains();
  }
  return NamedGains{};
}

NamedGains mission_gains(const Mission& m) {
  NamedGains g = default_gains(m.controller.kind, m.scenario.kind);
  for (const auto& [name, value] : m.gains) g.set(name, value);
  return g;
}

bool controller_flies(ControllerKind kind, const Scenario& s) {
  switch (kind) {
    case ControllerKind::kPid:
    case ControllerKind::kBackstepping:
      return s.kind == ScenarioKind::kQuadrotor;
    case ControllerKind::kAdaptive:
      return true;  // adaptive backstepping, or the example's own adaptive law
  }
  return false;
}

QuadrotorRun run_mission(const Mission& m) {
  assert(m.scenario.kind == ScenarioKind::kQuadrotor && "use run_tracking_mission");
  const QuadrotorPlant plant = [&] {
    QuadrotorPlant p = make_plant(m.vehicle, m.scenario);
    p.ideal_rotors = m.controller.drive.ideal_rotors;
    return p;
  }();
  const NamedGains gains = mission_gains(m);
  switch (m.controller.kind) {
    case ControllerKind::kPid: {
      CascadePidOptions o = m.controller.pid;
      o.drive = m.controller.drive;
      CascadePid c(m.vehicle, m.scenario.reference, gains, o);
      return simulate_quadrotor(plant, c, m.scenario, m.simulation);
    }
    case ControllerKind::kBackstepping: {
      BacksteppingOptions o = m.controller.backstepping;
      o.drive = m.controller.drive;
      Backstepping c(m.vehicle, m.scenario.reference, gains, o);
      return simulate_quadrotor(plant, c, m.scenario, m.simulation);
    }
    case ControllerKind::kAdaptive: {
      BacksteppingOptions o = m.controller.backstepping;
      o.drive = m.controller.drive;
      AdaptiveBackstepping c(m.vehicle, m.scenario.reference, gains, o);
      return simulate_quadrotor(plant, c, m.scenario, m.simulation);
    }
  }
  return {};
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
