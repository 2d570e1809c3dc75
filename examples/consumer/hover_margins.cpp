// Flies Table 3.3's PID on aerodrome and prints its ITAE and the roll loop's phase margin at
// hover, through the installed library.
#include <cstdio>

#include "quadtune/linear/loop_analysis.hpp"
#include "quadtune/sim/mission.hpp"

int main() {
  using namespace quadtune;
  Mission m;  // thesis vehicle, cascade PID with Table 3.3's gains
  m.scenario = builtin_scenario("aerodrome").value();
  const QuadrotorRun run = run_mission(m);
  const LoopAnalysis a =
      analyze_mission(m, QuadrotorPlant::nominal(m.vehicle), mission_gains(m), HoverPoint{});
  std::printf("aerodrome ITAE %.1f m s^2, roll PM %.1f deg\n", run.metrics.position.itae,
              a.loops[1].margins.phase_margin_deg);
  return run.status.failed ? 1 : 0;
}
