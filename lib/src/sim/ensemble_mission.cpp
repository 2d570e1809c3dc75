#include "quadtune/sim/ensemble_mission.hpp"

#include <vector>

#include "quadtune/control/registry.hpp"

namespace quadtune {

bool flies_in_lanes(const Mission& m, size_t count) {
  return count > 1 && m.scenario.kind == ScenarioKind::kQuadrotor &&
         m.simulation.integrator == Integrator::kRk4;
}

EnsembleFlight fly_in_lanes(std::span<const Mission> missions, const NamedGains& gains) {
  std::vector<QuadrotorPlant> plants;
  for (const Mission& m : missions) plants.push_back(mission_plant(m));
  const Mission& m0 = missions.front();
  return with_ensemble_law(m0.controller, m0.vehicle, m0.scenario.reference, gains, [&](auto& law) {
    return fly_ensemble(plants, law, m0.scenario, m0.simulation);
  });
}

}  // namespace quadtune
