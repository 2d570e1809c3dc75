#include "quadtune/tune/validation.hpp"

#include <algorithm>
#include <cstdio>

namespace quadtune {
namespace {

Mission with_gains(const Mission& base, const Scenario& s, const PlantSample& p,
                   const NamedGains& g) {
  Mission m = base;
  m.scenario = perturbed(s, p);
  m.simulation.log_every_steps = 0;
  m.gains.clear();
  for (const GainSpec& spec : g.specs()) m.gains.emplace_back(spec.name, spec.value);
  return m;
}

// Fills f.regressed and f.why from the two flights.
void judge(ValidationFlight& f, double tolerance) {
  const RunStatus &a = f.initial.status, &b = f.best.status;
  char buf[160];
  if (b.failed && (!a.failed || b.failure_time_s < a.failure_time_s)) {
    std::snprintf(buf, sizeof buf, "the tuned gains fail at %.3g s%s", b.failure_time_s,
                  a.failed ? " (earlier than the start)" : " (the start flies)");
    f.regressed = true;
    f.why = buf;
    return;
  }
  if (a.failed || b.failed) return;  // the tuned gains fly longer or both fail alike
  const double before = f.initial.metrics.position.itae, after = f.best.metrics.position.itae;
  if (after > before * (1.0 + tolerance)) {
    std::snprintf(buf, sizeof buf, "position ITAE %.4g -> %.4g m s^2 (%+.1f %%)", before, after,
                  100.0 * (after / before - 1.0));
    f.regressed = true;
    f.why = buf;
  }
}

}  // namespace

std::vector<ScenarioValidation> validate_gains(const Mission& base,
                                               const std::vector<PlantSample>& plants,
                                               const std::vector<Scenario>& scenarios,
                                               const NamedGains& initial, const NamedGains& best,
                                               const ValidationOptions& o) {
  const size_t P = plants.size(), S = scenarios.size();
  std::vector<ValidationFlight> flights(S * P);
  const long total = static_cast<long>(2 * S * P);
  std::vector<char> flown(static_cast<size_t>(total), 0);
#pragma omp parallel for schedule(dynamic, 1)
  for (long k = 0; k < total; ++k) {
    if (o.stop && o.stop->load(std::memory_order_relaxed)) continue;
    const size_t i = static_cast<size_t>(k / 2);
    const bool tuned = k % 2 == 1;
    const Mission m = with_gains(base, scenarios[i / P], plants[i % P], tuned ? best : initial);
    (tuned ? flights[i].best : flights[i].initial) = run_mission(m);
    flown[static_cast<size_t>(k)] = 1;
  }
  // The leading scenarios whose every flight was flown (all of them unless stopped).
  size_t complete = 0;
  while (complete < S && std::all_of(flown.begin() + static_cast<long>(2 * P * complete),
                                     flown.begin() + static_cast<long>(2 * P * (complete + 1)),
                                     [](char f) { return f != 0; }))
    ++complete;
  std::vector<ScenarioValidation> out(complete);
  for (size_t s = 0; s < complete; ++s) {
    out[s].scenario = scenarios[s];
    for (size_t p = 0; p < P; ++p) {
      ValidationFlight f = std::move(flights[s * P + p]);
      f.plant = p;
      judge(f, o.tolerance);
      out[s].regressed = out[s].regressed || f.regressed;
      out[s].flights.push_back(std::move(f));
    }
  }
  return out;
}

bool any_regressed(const std::vector<ScenarioValidation>& v) {
  for (const ScenarioValidation& s : v)
    if (s.regressed) return true;
  return false;
}

}  // namespace quadtune
