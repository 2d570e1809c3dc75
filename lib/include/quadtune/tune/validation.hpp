// Validation of tuned gains (DESIGN principle 10): the start gains and the tuned ones
// flown on scenarios that were not tuned on, on the nominal plant and on the tuning problem's
// plant samples, and a regression flag wherever the tuned gains do worse than the start.
//
// "Worse" is judged on what tracking a mission is for: the tuned gains regress on a flight
// when they fail where the start flew (or fail earlier), or when their position ITAE exceeds
// the start's by more than `tolerance` (relative). Effort and yaw are reported, not judged.
//
//   std::vector<ScenarioValidation> v =
//       validate_gains(problem.options().base, problem.plants(), {helix_climb},
//                      problem.start_gains(), problem.gains_at(best_x));
//   bool any = any_regressed(v);
#pragma once

#include <atomic>
#include <string>
#include <vector>

#include "quadtune/control/named_gains.hpp"
#include "quadtune/sim/mission.hpp"
#include "quadtune/tune/flight_exchange.hpp"
#include "quadtune/tune/plant_sampling.hpp"

namespace quadtune {

struct ValidationFlight {
  size_t plant = 0;  // 0: nominal, then the samples
  QuadrotorRun initial, best;
  bool regressed = false;
  std::string why;  // e.g. "position ITAE 418.8 -> 512.3 m s^2" (empty if not regressed)
};

struct ScenarioValidation {
  Scenario scenario;
  std::vector<ValidationFlight> flights;  // one per plant
  bool regressed = false;                 // any flight regressed
};

struct ValidationOptions {
  double tolerance = 1e-9;  // relative ITAE increase that still counts as "no worse"
  // Not owned. Once it reads true no further flight starts, and only the scenarios whose every
  // flight was done are returned (an interrupted tuning reports what it verified).
  const std::atomic<bool>* stop = nullptr;
  // Not owned. With more than one process every rank calls validate_gains with the same
  // arguments and flies its share of the flights; rank 0 gets the whole validation, the other
  // ranks an empty list. nullptr: this process flies them all.
  FlightExchange* exchange = nullptr;
};

// Flies every scenario × plant with both gain sets (OpenMP, and over the processes of
// o.exchange; results in a fixed order, the same bits however they were spread).
// Scenarios come back in their order; after a stop, the first ones that were flown whole.
std::vector<ScenarioValidation> validate_gains(const Mission& base,
                                               const std::vector<PlantSample>& plants,
                                               const std::vector<Scenario>& scenarios,
                                               const NamedGains& initial, const NamedGains& best,
                                               const ValidationOptions& o = {});

bool any_regressed(const std::vector<ScenarioValidation>& v);

}  // namespace quadtune
