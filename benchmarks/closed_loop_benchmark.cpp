// Throughput of the simulation kernel (printed, never asserted).
//
//   Handwritten    a plain loop of the same model and PID (handwritten_baseline.cpp): the
//                  yardstick for what the abstractions cost
//   PlantOnly      open-loop RK4 of the 16-state model at hover voltage: the floor
//   AerodromePid   the 50 s aerodrome mission at 1 ms with the thesis PID, metrics on
//   AerodromePidLogged   the same with a trajectory logged every 10 steps
//
// Counters: steps_per_s (integration steps per second of wall time) and mission_ms.
#include <benchmark/benchmark.h>

#include "handwritten_baseline.hpp"
#include "quadtune/control/cascade_pid.hpp"
#include "quadtune/model/trim.hpp"
#include "quadtune/sim/mission.hpp"

using namespace quadtune;

static void Handwritten(benchmark::State& state) {
  long steps = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(bench::handwritten_aerodrome());
    steps += 50'000;
  }
  state.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
}
BENCHMARK(Handwritten)->Unit(benchmark::kMillisecond);

static void PlantOnly(benchmark::State& state) {
  const VehicleParams v = thesis_vehicle();
  const QuadrotorPlant plant = QuadrotorPlant::nominal(v);
  const HoverTrim trim = hover_trim(v);
  const QuadInput<double> u = QuadInput<double>::Constant(trim.voltage + 0.01);
  long steps = 0;
  for (auto _ : state) {
    QuadState<double> x = trim.state;
    for (int k = 0; k < 50'000; ++k) x = rk4_step(plant, k * 1e-3, x, u, 1e-3);
    benchmark::DoNotOptimize(x);
    steps += 50'000;
  }
  state.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
}
BENCHMARK(PlantOnly)->Unit(benchmark::kMillisecond);

static void mission(benchmark::State& state, int log_every) {
  Mission m;
  m.scenario = *builtin_scenario("aerodrome");
  m.simulation.log_every_steps = log_every;
  long steps = 0;
  for (auto _ : state) {
    const QuadrotorRun run = run_mission(m);
    benchmark::DoNotOptimize(run.metrics.position.ise);
    steps += run.status.steps;
  }
  state.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
}
static void AerodromePid(benchmark::State& state) {
  mission(state, 0);
}
static void AerodromePidLogged(benchmark::State& state) {
  mission(state, 10);
}
BENCHMARK(AerodromePid)->Unit(benchmark::kMillisecond);
BENCHMARK(AerodromePidLogged)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
