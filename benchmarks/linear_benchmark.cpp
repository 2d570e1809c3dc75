// Linear analysis of one gain set: trim, Jet linearization of the closed loop, the six
// loops broken in turn with every margin, and the multi-loop disk margin. Printed, never
// asserted; the target is under 1 ms so that margin constraints cost little in the tuner.
#include <benchmark/benchmark.h>

#include "quadtune/linear/loop_analysis.hpp"

using namespace quadtune;

namespace {

void analysis(benchmark::State& state, bool open_loop, bool multiloop) {
  const VehicleParams v = thesis_vehicle();
  const QuadrotorPlant plant = QuadrotorPlant::nominal(v);
  const NamedGains g = CascadePid::default_gains();
  AnalysisOptions o;
  o.open_loop_models = open_loop;
  o.multiloop = multiloop;
  for (auto _ : state) {
    LoopAnalysis a = analyze_pid(v, plant, g, {}, HoverPoint{}, o);
    benchmark::DoNotOptimize(a.loops.back().margins.phase_margin_deg);
  }
}

void BM_LinearAnalysis_Tuner(benchmark::State& s) {
  analysis(s, false, false);
}
void BM_LinearAnalysis_Full(benchmark::State& s) {
  analysis(s, true, true);
}

void BM_ClosedLoopJacobian(benchmark::State& state) {
  const VehicleParams v = thesis_vehicle();
  const QuadrotorPlant plant = QuadrotorPlant::nominal(v);
  const NamedGains g = CascadePid::default_gains();
  for (auto _ : state) {
    ClosedLoopModel m = pid_closed_loop(v, plant, g, {}, HoverPoint{}, {LoopPoint::kU2});
    benchmark::DoNotOptimize(m.sys.A(0, 0));
  }
}

void BM_LoopMargins(benchmark::State& state) {
  const VehicleParams v = thesis_vehicle();
  const StateSpace L =
      loop_transfer(pid_closed_loop(v, QuadrotorPlant::nominal(v), CascadePid::default_gains(), {},
                                    HoverPoint{}, {LoopPoint::kU2}));
  for (auto _ : state) benchmark::DoNotOptimize(loop_margins(L).phase_margin_deg);
}

}  // namespace

BENCHMARK(BM_LinearAnalysis_Tuner)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LinearAnalysis_Full)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ClosedLoopJacobian)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LoopMargins)->Unit(benchmark::kMicrosecond);
