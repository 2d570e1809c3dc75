#include "quadtune/tune/comparison.hpp"

#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>

#include "quadtune/sim/ensemble_mission.hpp"
#include "quadtune/tune/quantile_sketch.hpp"

namespace quadtune {
namespace {

ComparisonRun reduce(const QuadrotorRun& run) {
  ComparisonRun r;
  r.failed = run.status.failed;
  r.failure_time_s = run.status.failure_time_s;
  const QuadrotorMetrics& m = run.metrics;
  r.itae = m.position.itae;
  r.position_rms_m = m.position.rms();
  r.yaw_rms_rad = m.yaw.rms();
  r.effort_voltage = m.effort_voltage;
  r.max_tilt_deg = m.max_tilt_rad * 180.0 / std::numbers::pi;
  r.saturation_fraction = m.saturation_fraction();
  r.final_position_error_m = m.final_position_error_m;
  return r;
}

// The figures of one cell as its runs are folded in (plant order): sums, worst values and the
// sketches of the six statistics, in ComparisonCell's order.
struct CellAccumulator {
  static constexpr int kStatistics = 6;
  static std::array<double, kStatistics> values(const ComparisonRun& r) {
    return {r.itae,           r.position_rms_m, r.yaw_rms_rad,
            r.effort_voltage, r.max_tilt_deg,   r.final_position_error_m};
  }

  int runs = 0, failures = 0, flown = 0;
  std::array<double, kStatistics> sum{}, worst{};
  std::array<QuantileSketch, kStatistics> sketch;
  double saturation_sum = 0.0;

  void add(const ComparisonRun& r) {
    ++runs;
    if (r.failed) {
      ++failures;
      return;
    }
    const auto v = values(r);
    for (int q = 0; q < kStatistics; ++q) {
      sum[q] += v[q];
      worst[q] = flown == 0 ? v[q] : std::max(worst[q], v[q]);
      if (!std::isnan(v[q])) sketch[q].add(v[q]);
    }
    saturation_sum += r.saturation_fraction;
    ++flown;
  }

  ComparisonCell cell(size_t entry, size_t scenario) const {
    ComparisonCell c;
    c.entry = entry;
    c.scenario = scenario;
    c.runs = runs;
    c.failures = failures;
    Statistic* stats[kStatistics] = {&c.itae,         &c.position_rms_m,
                                     &c.yaw_rms_rad,  &c.effort_voltage,
                                     &c.max_tilt_deg, &c.final_position_error_m};
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    for (int q = 0; q < kStatistics; ++q) {
      Statistic& s = *stats[q];
      s.mean = flown > 0 ? sum[q] / flown : nan;
      s.worst = flown > 0 ? worst[q] : nan;
      s.p50 = flown > 0 ? sketch[q].quantile(0.50) : nan;
      s.p95 = flown > 0 ? sketch[q].quantile(0.95) : nan;
      s.p99 = flown > 0 ? sketch[q].quantile(0.99) : nan;
    }
    c.saturation_fraction_mean = flown > 0 ? saturation_sum / flown : 0.0;
    c.failure_rate = runs > 0 ? static_cast<double>(failures) / runs : 0.0;
    return c;
  }
};

// The flights of a block are flown in groups: up to kEnsembleGroup consecutive plants of one
// entry and scenario share an ensemble flight (sim/ensemble_mission.hpp: as many ensembles as the
// processor's kernel needs) when the law has an ensemble instance and the integrator is RK4;
// otherwise, and for a group of one plant, each flies alone. Groups are fixed by the plant order
// and the same on every processor, so results depend neither on threads nor on ranks.
struct FlightGroup {
  size_t entry, scenario, first, count;  // plants first … first + count − 1 of the block
};

FlightGroup group_of(size_t g, size_t S, size_t Pb) {
  constexpr size_t G = kEnsembleGroup;
  const size_t per_cell = (Pb + G - 1) / G;
  const size_t cell = g / per_cell, k = g % per_cell;
  const size_t first = k * G;
  return {cell / S, cell % S, first, std::min<size_t>(G, Pb - first)};
}

// The mission of entry e on scenario s perturbed by `plant`.
Mission flight_mission(const ComparisonOptions& o, size_t e, size_t s, const PlantSample& plant) {
  Mission m = o.base;
  m.controller.kind = o.entries[e].controller;
  m.gains = o.entries[e].gains;
  m.scenario = perturbed(o.scenarios[s], plant);
  m.simulation.log_every_steps = 0;
  return m;
}

// Flies group g of a block into runs[(entry · S + scenario) · Pb + plant].
void fly_group(const ComparisonOptions& o, const std::vector<PlantSample>& plants,
               size_t first_plant, const FlightGroup& g, std::vector<ComparisonRun>& runs) {
  const size_t S = o.scenarios.size(), Pb = plants.size();
  const size_t base = (g.entry * S + g.scenario) * Pb + g.first;
  auto label = [&](ComparisonRun r, size_t p) {
    r.entry = g.entry;
    r.scenario = g.scenario;
    r.plant = first_plant + g.first + p;
    return r;
  };
  std::vector<Mission> missions;
  for (size_t p = 0; p < g.count; ++p)
    missions.push_back(flight_mission(o, g.entry, g.scenario, plants[g.first + p]));
  if (!flies_in_lanes(missions[0], g.count)) {
    for (size_t p = 0; p < g.count; ++p)
      runs[base + p] = label(reduce(run_mission(missions[p])), p);
    return;
  }
  const std::vector<LaneFlight> lanes = fly_in_lanes(missions, mission_gains(missions[0]));
  for (size_t p = 0; p < g.count; ++p) {
    QuadrotorRun run;
    run.status = lanes[p].status;
    run.metrics = lanes[p].metrics;
    runs[base + p] = label(reduce(run), p);
  }
}

}  // namespace

ComparisonResult run_comparison(const ComparisonOptions& o,
                                const std::function<void(int, int)>& progress,
                                const std::atomic<bool>* interrupt,
                                const BatchProcesses& processes) {
  const auto t0 = std::chrono::steady_clock::now();
  const size_t E = o.entries.size(), S = o.scenarios.size();
  const size_t rank = static_cast<size_t>(processes.rank),
               size = static_cast<size_t>(processes.size);
  PlantSampler sampler(o.robust);
  const size_t P = sampler.size();
  // This process's share of every block: flight groups g ≡ rank (mod size).
  auto share = [&](size_t n) { return n > rank ? (n - rank + size - 1) / size : 0; };
  constexpr size_t G = kEnsembleGroup;
  auto groups = [&](size_t Pb) { return E * S * ((Pb + G - 1) / G); };
  size_t mine_total = 0;  // flights
  for (size_t first = 0; first < P; first += kComparisonBlock) {
    const size_t Pb = std::min(kComparisonBlock, P - first);
    for (size_t j = 0; j < share(groups(Pb)); ++j)
      mine_total += group_of(rank + j * size, S, Pb).count;
  }

  ComparisonResult out;
  out.plant_count = P;
  std::vector<CellAccumulator> cells(E * S);
  std::vector<PlantSample> block;
  std::vector<ComparisonRun> runs;
  std::vector<char> done;
  int finished = 0;
  bool stop = false;
  for (size_t first = 0; first < P && !stop; first += kComparisonBlock) {
    const size_t Pb = std::min(kComparisonBlock, P - first);
    block.clear();
    for (size_t p = 0; p < Pb; ++p) block.push_back(sampler.next());
    const size_t n = E * S * Pb;
    runs.assign(n, ComparisonRun{});
    done.assign(n, 0);
    const long mine = static_cast<long>(share(groups(Pb)));
#pragma omp parallel for schedule(dynamic, 1)
    for (long j = 0; j < mine; ++j) {
      if (interrupt && interrupt->load()) continue;
      const FlightGroup g = group_of(rank + static_cast<size_t>(j) * size, S, Pb);
      fly_group(o, block, first, g, runs);
      const size_t at = (g.entry * S + g.scenario) * Pb + g.first;
      for (size_t p = 0; p < g.count; ++p) done[at + p] = 1;
#pragma omp critical(quadtune_comparison_progress)
      {
        finished += static_cast<int>(g.count);
        if (progress) progress(finished, static_cast<int>(mine_total));
      }
    }
    stop = interrupt && interrupt->load();
    if (processes.exchange) stop = processes.exchange(runs, done, stop);
    if (rank != 0) continue;
    // Fold the block in the fixed order, whoever flew it.
    for (size_t i = 0; i < n; ++i) {
      if (!done[i]) continue;
      cells[i / Pb].add(runs[i]);
      ++out.simulations;
      if (o.keep_runs) out.runs.push_back(runs[i]);
    }
    if (o.keep_runs) out.plants.insert(out.plants.end(), block.begin(), block.end());
  }
  out.interrupted = out.simulations < E * S * P;
  for (size_t e = 0; e < E; ++e)
    for (size_t s = 0; s < S; ++s) out.cells.push_back(cells[e * S + s].cell(e, s));
  out.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace quadtune
