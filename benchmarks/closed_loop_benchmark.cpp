// Throughput of the simulation kernel (printed, never asserted).
//
//   Handwritten    a plain loop of the same model and PID (handwritten_baseline.cpp): the
//                  yardstick for what the abstractions cost
//   PlantOnly      open-loop RK4 of the 16-state model at hover voltage: the floor
//   mission/<Controller>_<scenario>   a whole mission with metrics on (and one with a
//                  trajectory logged every 10 steps)
//
// Counters: steps_per_s (integration steps per second of wall time) and mission_ms.
#include <benchmark/benchmark.h>

#include "handwritten_baseline.hpp"
#include "quadtune/autodiff.hpp"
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

static void mission(benchmark::State& state, ControllerKind kind, const char* scenario,
                    int log_every) {
  Mission m;
  m.controller.kind = kind;
  m.scenario = *builtin_scenario(scenario);
  m.simulation.log_every_steps = log_every;
  const bool quad = m.scenario.kind == ScenarioKind::kQuadrotor;
  long steps = 0;
  for (auto _ : state) {
    if (quad) {
      const QuadrotorRun run = run_mission(m);
      benchmark::DoNotOptimize(run.metrics.position.ise);
      steps += run.status.steps;
    } else {
      const TrackingRun run = run_tracking_mission(m);
      benchmark::DoNotOptimize(run.metrics.error.ise);
      steps += run.status.steps;
    }
  }
  state.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
}

// The thesis PID on the 50 s aerodrome mission at 1 ms (the headline figure).
BENCHMARK_CAPTURE(mission, Pid_aerodrome, ControllerKind::kPid, "aerodrome", 0)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(mission, Pid_aerodrome_logged, ControllerKind::kPid, "aerodrome", 10)
    ->Unit(benchmark::kMillisecond);
// Every other controller on its thesis scenario.
BENCHMARK_CAPTURE(mission, Backstepping_helix_climb, ControllerKind::kBackstepping, "helix-climb",
                  0)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(mission, Backstepping_aerodrome, ControllerKind::kBackstepping, "aerodrome", 0)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(mission, Adaptive_adaptive_yaw, ControllerKind::kAdaptive, "adaptive-yaw", 0)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(mission, Adaptive_adaptive_altitude, ControllerKind::kAdaptive,
                  "adaptive-altitude", 0)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(mission, Mrac_mrac_sine, ControllerKind::kAdaptive, "mrac-sine", 0)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(mission, RotorAsmc_rotor_asmc, ControllerKind::kAdaptive, "rotor-asmc", 0)
    ->Unit(benchmark::kMillisecond);

// The gradient of the aerodrome position ISE with respect to all 18 PID gains, by forward-mode
// ceres::Jet through the whole closed loop (one mission, no finite differences).
static void PidGradient_aerodrome(benchmark::State& state) {
  const Scenario s = *builtin_scenario("aerodrome");
  const VehicleParams v = thesis_vehicle();
  const QuadrotorPlant plant = make_plant(v, s);
  const NamedGains defaults = CascadePid::default_gains();
  std::array<GainJet, 18> g;
  for (int k = 0; k < 18; ++k) g[k] = GainJet(defaults.specs()[k].value, k);
  long steps = 0;
  for (auto _ : state) {
    CascadePidT<GainJet> pid(v, s.reference, g);
    QuadState<GainJet> x = initial_state(plant, s).cast<GainJet>();
    pid.reset(0.0, x);
    GainJet ise(0.0);
    auto observe = [&](double t, const QuadState<GainJet>& st, const QuadInput<GainJet>&,
                       double dt) {
      const GainJet ex = st[idx::x] - s.reference.x.value(t);
      const GainJet ey = st[idx::y] - s.reference.y.value(t);
      const GainJet ez = st[idx::z] - s.reference.z.value(t);
      ise += (ex * ex + ey * ey + ez * ez) * dt;
      return FailureKind::kNone;
    };
    steps += run_closed_loop(plant, pid, x, s.duration_s, SimulationOptions{}, observe).steps;
    benchmark::DoNotOptimize(ise.v);
  }
  state.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
}
BENCHMARK(PidGradient_aerodrome)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
