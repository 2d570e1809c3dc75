#include "quadtune/tune/validation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "quadtune/sim/run_packing.hpp"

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
  const size_t total = 2 * S * P;
  const bool spread = o.exchange && o.exchange->size() > 1;
  const size_t rank = spread ? static_cast<size_t>(o.exchange->rank()) : 0,
               size = spread ? static_cast<size_t>(o.exchange->size()) : 1;
  // Flight k = 2 i + t flies scenario i / P on plant i mod P with the start's gains (t = 0) or
  // the tuned ones (t = 1), scenario by scenario (a stop leaves whole leading scenarios). Rank
  // (i + t) mod size flies it: every rank gets both gain sets' flights of every scenario.
  const auto owner = [size](size_t k) { return (k / 2 + k % 2) % size; };
  std::vector<size_t> mine;
  for (size_t k = 0; k < total; ++k)
    if (owner(k) == rank) mine.push_back(k);
  std::vector<QuadrotorRun> runs(total);
  std::vector<char> flown(total, 0);
#pragma omp parallel for schedule(dynamic, 1)
  for (long j = 0; j < static_cast<long>(mine.size()); ++j) {
    if (o.stop && o.stop->load(std::memory_order_relaxed)) continue;
    const size_t k = mine[static_cast<size_t>(j)], i = k / 2;
    const Mission m = with_gains(base, scenarios[i / P], plants[i % P], k % 2 ? best : initial);
    runs[k] = run_mission(m);
    flown[k] = 1;
  }
  if (spread) {
    std::vector<double> part;
    for (size_t k : mine)
      if (flown[k]) {
        part.push_back(static_cast<double>(k));
        pack_run(runs[k], part);
      }
    const std::vector<std::vector<double>> parts = o.exchange->gather(part);
    if (rank != 0) return {};
    for (size_t r = 1; r < parts.size(); ++r)
      for (const double *p = parts[r].data(), *end = p + parts[r].size(); p < end;) {
        const double at = *p++;
        if (!(at >= 0.0 && at < static_cast<double>(total) && at == std::floor(at)) ||
            owner(static_cast<size_t>(at)) != r)
          throw std::runtime_error("validation exchange: a flight from the wrong rank");
        const size_t k = static_cast<size_t>(at);
        p = unpack_run(p, end, &runs[k]);
        flown[k] = 1;
      }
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
      ValidationFlight f;
      f.initial = std::move(runs[2 * (s * P + p)]);
      f.best = std::move(runs[2 * (s * P + p) + 1]);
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
