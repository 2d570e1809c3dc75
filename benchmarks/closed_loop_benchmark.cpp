// Throughput of the simulation kernel (printed, never asserted).
//
//   Handwritten    a plain loop of the default PID aerodrome mission (handwritten_baseline.cpp,
//                  held to run_mission by a test): the yardstick for what the abstractions cost
//   HandwrittenGainsAsData  the same loop with its 18 gains read at run time and an integral
//                  (anti-windup) on all six loops, as a loop flying a tuner's gains must be
//   PlantOnly      open-loop RK4 of the 16-state model at hover voltage: the floor
//   mission/<Controller>_<scenario>   a whole mission with metrics on (and one with a
//                  trajectory logged every 10 steps)
//   cost/<Controller>_<scenario>      the tuner's flight: cost terms only (the Handwritten work,
//                  with IAE, the yaw error's integrals and effort besides)
//   gradient/<Controller>_<scenario>  the same flight in ceres::Jet over all the law's gains
//                  (counter jet_width: the law's gains rounded up to the SIMD width)
//   kernel_gradient/<Controller>_<scenario>_<kernel>  the tuner's gradient flight in each
//                  gradient kernel (portable, x86-64-v3, x86-64-v4)
//   ensemble/<Controller>_<scenario>  kLaneWidth plants in the build's own SIMD lanes
//   ensemble_kernel/<Controller>_<scenario>_<kernel>  as many plants as an ensemble kernel's
//                  lanes in it (portable 2, x86-64-v3 4, x86-64-v4 8): what quadtune-bench and
//                  robust tuning fly
//
// Every law of the registry is measured on the scenario it is shown on (its LawEntry's
// showcase_scenario), so a law added to the list is benchmarked with no line here; a few
// further cases follow each family.
//
// Counters: steps_per_s (integration steps per second of wall time) and mission_ms.
#include <benchmark/benchmark.h>

#include <cctype>
#include <string>
#include <type_traits>

#include "handwritten_baseline.hpp"
#include "quadtune/autodiff.hpp"
#include "quadtune/control/registry.hpp"
#include "quadtune/model/trim.hpp"
#include "quadtune/model/vehicle_presets.hpp"
#include "quadtune/sim/ensemble_flight.hpp"
#include "quadtune/sim/ensemble_mission.hpp"
#include "quadtune/sim/flight.hpp"
#include "quadtune/sim/mission.hpp"
#include "tune/gradient_flight.hpp"

using namespace quadtune;

namespace {

// "Pid_aerodrome", "Adaptive_adaptive_yaw", "RotorAsmc_rotor_asmc": the law's --controller name
// (a quadrotor law) or its own name (a single-state example) and the scenario, in identifier
// case.
std::string case_name(std::string_view law, std::string_view scenario) {
  std::string out;
  bool upper = true;
  for (char ch : law) {
    if (ch == '-') {
      upper = true;
      continue;
    }
    out += upper ? static_cast<char>(std::toupper(static_cast<unsigned char>(ch))) : ch;
    upper = false;
  }
  out += '_';
  for (char ch : scenario) out += ch == '-' ? '_' : ch;
  return out;
}

// Registers fn(state, kind, scenario) as <family>/<Law>_<scenario> for every law (the
// quadrotor laws only, unless `examples`), in the registry's order.
template <typename Fn>
bool for_every_law(const std::string& family, bool examples, Fn fn) {
  for (const LawEntry& law : laws()) {
    const bool quad = law.scenarios == ScenarioKind::kQuadrotor;
    if (!quad && !examples) continue;
    const std::string name =
        family + "/" +
        case_name(quad ? controller_name(law.controller) : law.name, law.showcase_scenario);
    benchmark::RegisterBenchmark(name.c_str(), fn, law.controller, law.showcase_scenario.data())
        ->Unit(benchmark::kMillisecond);
  }
  return true;
}

}  // namespace

static void Handwritten(benchmark::State& state) {
  long steps = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(bench::handwritten_aerodrome().sum());
    steps += 50'000;
  }
  state.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
}
BENCHMARK(Handwritten)->Unit(benchmark::kMillisecond);

// The same loop with its gains as data and an integral on all six loops (handwritten_baseline.hpp):
// what of the missions' gap to Handwritten is the gains being data rather than constants.
static void HandwrittenGainsAsData(benchmark::State& state) {
  bench::HandwrittenGains gains;
  benchmark::DoNotOptimize(gains);  // data, as a tuner's gains are: not folded into the loop
  long steps = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(bench::handwritten_aerodrome(gains).sum());
    steps += 50'000;
  }
  state.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
}
BENCHMARK(HandwrittenGainsAsData)->Unit(benchmark::kMillisecond);

static void PlantOnly(benchmark::State& state) {
  const VehicleParams v = thesis_vehicle();
  const QuadrotorPlant plant = QuadrotorPlant::nominal(v);
  const HoverTrim trim = hover_trim(v);
  const QuadInput<double> u = QuadInput<double>::Constant(trim.voltage + 0.01);
  long steps = 0;
  for (auto _ : state) {
    QuadState<double> x = trim.state;
    // As the closed loop steps it: the attitude's trigonometry at x taken once a step and
    // stepped to the other stages (rk4.hpp), 3 sincos a step rather than 12.
    for (int k = 0; k < 50'000; ++k)
      x = rk4_step(plant, k * 1e-3, x, u, 1e-3, QuadrotorPlant::attitude_trig(x));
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

// Every law on its scenario (the thesis PID on the 50 s aerodrome mission at 1 ms first), then
// the PID with a trajectory logged and the other thesis scenarios of its laws.
static const bool kMissions = for_every_law(
    "mission", true, [](benchmark::State& st, ControllerKind kind, const char* scenario) {
      mission(st, kind, scenario, 0);
    });
BENCHMARK_CAPTURE(mission, Pid_aerodrome_logged, ControllerKind::kPid, "aerodrome", 10)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(mission, Backstepping_helix_climb, ControllerKind::kBackstepping, "helix-climb",
                  0)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(mission, Adaptive_adaptive_altitude, ControllerKind::kAdaptive,
                  "adaptive-altitude", 0)
    ->Unit(benchmark::kMillisecond);

// The tuner's flight of a mission: the cost terms alone (ISE, IAE, ITAE of position and yaw,
// effort, peak tilt; no SPEC §6 extras), through the one kernel (sim/flight.hpp) and the
// accumulator the tuner uses. In double (cost/<Law>_<scenario>: Handwritten's work and a few
// more integrals) and in the law's GradientJet over all its gains (gradient/<Law>_<scenario>:
// PID 18, backstepping 12, adaptive backstepping 16; the exact gradient in one mission, no
// finite differences).
// gradient / cost of the same law is the multiple a gradient costs.
template <typename T>
static void cost_flight(benchmark::State& state, ControllerKind kind, const char* scenario,
                        const VehicleParams& vehicle = thesis_vehicle()) {
  Mission m;
  m.vehicle = vehicle;
  m.controller.kind = kind;
  m.scenario = *builtin_scenario(scenario);
  const QuadrotorPlant plant = mission_plant(m);
  const NamedGains g = mission_gains(m);
  std::vector<T> gains(g.size());
  for (size_t k = 0; k < g.size(); ++k) {
    if constexpr (std::is_same_v<T, double>)
      gains[k] = g.specs()[k].value;
    else
      gains[k] = T(g.specs()[k].value, static_cast<int>(k));
  }
  long steps = 0;
  for (auto _ : state) {
    MissionAccumulatorT<T> acc = mission_accumulator<T>(plant, m.scenario, false);
    QuadState<T> x;
    const RunStatus st = with_quadrotor_law<T>(
        m.controller, m.vehicle, m.scenario.reference, std::span<const T>(gains), [&](auto& law) {
          return fly(plant, law, m.scenario, m.simulation, acc, x,
                     [](double, const auto&, const auto&, double) {});
        });
    benchmark::DoNotOptimize(value_of(acc.terms().position_itae));
    steps += st.steps;
  }
  state.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
  state.counters["missions_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["gains"] = static_cast<double>(g.size());
}
static void cost(benchmark::State& state, ControllerKind kind, const char* scenario) {
  cost_flight<double>(state, kind, scenario);
}
static void gradient(benchmark::State& state, ControllerKind kind, const char* scenario) {
  with_gradient_jet(kind, [&]<typename Jet>(std::type_identity<Jet>) {
    cost_flight<Jet>(state, kind, scenario);
    state.counters["jet_width"] = Jet::DIMENSION;
  });
}
static const bool kCosts = for_every_law("cost", false, cost);

// The PID's cost flight of aerodrome on the x500 as PX4 sees it (gyro and D-term filters,
// the estimate held at 100 Hz, IMU and estimate noise, a 3 ms motor delay: model/sensing.hpp)
// and on the same airframe with perfect sensing: x500_sensing / x500_perfect is what the
// sensing costs a flight.
static void x500(benchmark::State& state, bool sensing) {
  VehicleParams v = *vehicle_preset("x500");
  if (!sensing) v.sensing = SensingParams{};
  cost_flight<double>(state, ControllerKind::kPid, "aerodrome", v);
}
BENCHMARK_CAPTURE(x500, Pid_aerodrome_sensing, true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(x500, Pid_aerodrome_perfect, false)->Unit(benchmark::kMillisecond);
static const bool kGradients = for_every_law("gradient", false, gradient);

// The tuner's gradient flight (tune/gradient_flight.hpp: the cost flight in the law's Jet, all
// its gains free, with the constraint quantities) in one gradient kernel (gradient_kernels.hpp):
// kernel_gradient/<Law>_<scenario>/<kernel>, portable = the build's own Jets (the gradient/
// figures above plus the quantities); x86-64-v3 (AVX2) and x86-64-v4 (AVX-512) are skipped on a
// processor without them. kernel_gradient / cost of the same law is what a portable build's
// tuner pays for a gradient on this processor.
static void kernel_gradient(benchmark::State& state, ControllerKind kind, const char* scenario,
                            const char* isa, std::size_t free_gains = SIZE_MAX) {
  Mission m;
  m.controller.kind = kind;
  m.scenario = *builtin_scenario(scenario);
  const CostWeights w;
  LeadingGainsFree f(m, nullptr, w, free_gains);
  long steps = 0;
  for (auto _ : state) {
    if (!fly_gradient_case_with(isa, f.request, f.result)) {
      state.SkipWithError("this processor does not run the kernel");
      return;
    }
    benchmark::DoNotOptimize(f.grad.data());
    steps += f.result.status.steps;
  }
  state.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
  state.counters["gains"] = static_cast<double>(f.values.size());
  state.counters["free"] = static_cast<double>(f.free.size());
}
// <family>/<Law>_<scenario>_<kernel> for every quadrotor law and each kernel: portable,
// x86-64-v3 and x86-64-v4.
template <typename Fn>
bool for_every_law_and_kernel(const std::string& family, Fn fn) {
  for (const LawEntry* law : quadrotor_laws())
    for (const char* isa : {"portable", "x86-64-v3", "x86-64-v4"}) {
      std::string name = family + "/" +
                         case_name(controller_name(law->controller), law->showcase_scenario) + "_" +
                         isa;
      for (char& ch : name)
        if (ch == '-') ch = '_';
      benchmark::RegisterBenchmark(name.c_str(), fn, law->controller, law->showcase_scenario.data(),
                                   isa)
          ->Unit(benchmark::kMillisecond);
    }
  return true;
}
static const bool kKernelGradients = for_every_law_and_kernel(
    "kernel_gradient", [](benchmark::State& st, ControllerKind kind, const char* scenario,
                          const char* isa) { kernel_gradient(st, kind, scenario, isa); });
// One loop's gains (x.kp, x.ki, x.kd) free, as `--free x.kp x.ki x.kd` tunes them: FewGainsJet.
BENCHMARK_CAPTURE(kernel_gradient, Pid_aerodrome_3free_portable, ControllerKind::kPid, "aerodrome",
                  "portable", 3)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(kernel_gradient, Pid_aerodrome_3free_x86_64_v3, ControllerKind::kPid, "aerodrome",
                  "x86-64-v3", 3)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(kernel_gradient, Pid_aerodrome_3free_x86_64_v4, ControllerKind::kPid, "aerodrome",
                  "x86-64-v4", 3)
    ->Unit(benchmark::kMillisecond);

// The same flight for kLaneWidth plants at once in SIMD lanes (sim/ensemble_flight.hpp): one
// iteration flies kLaneWidth missions (masses 0.486 kg + 2 % per lane), so missions_per_s
// against cost/<Law>_<scenario>'s is the ensemble's throughput gain on one core.
static void ensemble(benchmark::State& state, ControllerKind kind, const char* scenario) {
  Mission m;
  m.controller.kind = kind;
  m.scenario = *builtin_scenario(scenario);
  std::vector<QuadrotorPlant> plants;
  for (int i = 0; i < kLaneWidth; ++i) {
    plants.push_back(mission_plant(m));
    plants.back().mass = MassProfile::constant(0.486 * (1.0 + 0.02 * i));
  }
  const NamedGains g = mission_gains(m);
  long missions = 0;
  for (auto _ : state) {
    const EnsembleFlight f = with_ensemble_law(
        m.controller, m.vehicle, m.scenario.reference, g,
        [&](auto& law) { return fly_ensemble(plants, law, m.scenario, m.simulation); });
    benchmark::DoNotOptimize(lane_value(f.acc.terms().position_itae, 0));
    missions += kLaneWidth;
  }
  state.counters["missions_per_s"] =
      benchmark::Counter(static_cast<double>(missions), benchmark::Counter::kIsRate);
  state.counters["lanes"] = kLaneWidth;
}
static const bool kEnsembles = for_every_law("ensemble", false, ensemble);

// The same missions through an ensemble kernel (sim/ensemble_mission.hpp: the path of
// quadtune-bench and robust tuning), as many as its lanes; skipped on a processor without it.
// missions_per_s against cost/<Law>_<scenario>'s is what a portable build gains on one core.
static void ensemble_kernel(benchmark::State& state, ControllerKind kind, const char* scenario,
                            const char* isa) {
  const int lanes = ensemble_lanes(isa);
  if (lanes == 0) {
    state.SkipWithError("this processor does not run the kernel");
    return;
  }
  std::vector<Mission> missions(static_cast<size_t>(lanes));
  for (int i = 0; i < lanes; ++i) {
    Mission& m = missions[static_cast<size_t>(i)];
    m.controller.kind = kind;
    m.scenario = *builtin_scenario(scenario);
    m.scenario.plant.mass_scale = 1.0 + 0.02 * i;  // as ensemble/ above
  }
  const NamedGains g = mission_gains(missions[0]);
  long flown = 0;
  for (auto _ : state) {
    const std::vector<LaneFlight> f = fly_in_lanes_with(isa, missions, g);
    benchmark::DoNotOptimize(f[0].terms.position_itae);
    flown += lanes;
  }
  state.counters["missions_per_s"] =
      benchmark::Counter(static_cast<double>(flown), benchmark::Counter::kIsRate);
  state.counters["lanes"] = lanes;
}
static const bool kEnsembleKernels = for_every_law_and_kernel("ensemble_kernel", ensemble_kernel);

BENCHMARK_MAIN();
