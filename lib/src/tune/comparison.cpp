#include "quadtune/tune/comparison.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>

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

}  // namespace

size_t comparison_flights(const ComparisonOptions& o, size_t plants) {
  return o.entries.size() * o.scenarios.size() * plants;
}

ComparisonRun fly_comparison_run(const ComparisonOptions& o, const std::vector<PlantSample>& plants,
                                 size_t k) {
  const size_t S = o.scenarios.size(), P = plants.size();
  const size_t e = k / (S * P), s = (k / P) % S, p = k % P;
  Mission m = o.base;
  m.controller.kind = o.entries[e].controller;
  m.gains = o.entries[e].gains;
  m.scenario = perturbed(o.scenarios[s], plants[p]);
  m.simulation.log_every_steps = 0;
  ComparisonRun r = reduce(run_mission(m));
  r.entry = e;
  r.scenario = s;
  r.plant = p;
  return r;
}

void fly_comparison(const ComparisonOptions& o, const std::vector<PlantSample>& plants,
                    const std::vector<size_t>& flights, std::vector<ComparisonRun>& runs,
                    std::vector<char>& done, const std::function<void(int, int)>& progress,
                    const std::atomic<bool>* interrupt) {
  const long n = static_cast<long>(flights.size());
  int finished = 0;
#pragma omp parallel for schedule(dynamic, 1)
  for (long i = 0; i < n; ++i) {
    if (interrupt && interrupt->load()) continue;
    const size_t k = flights[static_cast<size_t>(i)];
    runs[k] = fly_comparison_run(o, plants, k);
    done[k] = 1;
#pragma omp critical(quadtune_comparison_progress)
    {
      ++finished;
      if (progress) progress(finished, static_cast<int>(n));
    }
  }
}

ComparisonResult summarize_comparison(const ComparisonOptions& o, std::vector<PlantSample> plants,
                                      const std::vector<ComparisonRun>& runs,
                                      const std::vector<char>& done) {
  ComparisonResult out;
  out.plants = std::move(plants);
  const size_t E = o.entries.size(), S = o.scenarios.size(), P = out.plants.size();
  size_t flown_total = 0;
  for (char d : done) flown_total += d ? 1 : 0;
  out.interrupted = flown_total < done.size();
  for (size_t e = 0; e < E; ++e) {
    for (size_t s = 0; s < S; ++s) {
      ComparisonCell c;
      c.entry = e;
      c.scenario = s;
      int flown = 0;
      Statistic* stats[] = {&c.itae,           &c.position_rms_m, &c.yaw_rms_rad,
                            &c.effort_voltage, &c.max_tilt_deg,   &c.final_position_error_m};
      for (size_t p = 0; p < P; ++p) {
        const size_t k = (e * S + s) * P + p;
        if (!done[k]) continue;
        const ComparisonRun& r = runs[k];
        ++c.runs;
        if (r.failed) {
          ++c.failures;
          continue;
        }
        const double values[] = {r.itae,           r.position_rms_m, r.yaw_rms_rad,
                                 r.effort_voltage, r.max_tilt_deg,   r.final_position_error_m};
        for (int q = 0; q < 6; ++q) {
          stats[q]->mean += values[q];
          stats[q]->worst = flown == 0 ? values[q] : std::max(stats[q]->worst, values[q]);
        }
        c.saturation_fraction_mean += r.saturation_fraction;
        ++flown;
      }
      for (Statistic* st : stats) {
        if (flown > 0) {
          st->mean /= flown;
        } else {
          st->mean = st->worst = std::numeric_limits<double>::quiet_NaN();
        }
      }
      c.saturation_fraction_mean = flown > 0 ? c.saturation_fraction_mean / flown : 0.0;
      c.failure_rate = c.runs > 0 ? static_cast<double>(c.failures) / c.runs : 0.0;
      out.cells.push_back(c);
    }
  }
  // Runs not flown (interrupted) are dropped from the list.
  for (size_t k = 0; k < runs.size(); ++k)
    if (done[k]) out.runs.push_back(runs[k]);
  return out;
}

ComparisonResult run_comparison(const ComparisonOptions& o,
                                const std::function<void(int, int)>& progress,
                                const std::atomic<bool>* interrupt) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<PlantSample> plants = sample_plants(o.robust);
  const size_t total = comparison_flights(o, plants.size());
  std::vector<ComparisonRun> runs(total);
  std::vector<char> done(total, 0);
  std::vector<size_t> all(total);
  for (size_t k = 0; k < total; ++k) all[k] = k;
  fly_comparison(o, plants, all, runs, done, progress, interrupt);
  ComparisonResult out = summarize_comparison(o, std::move(plants), runs, done);
  out.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace quadtune
