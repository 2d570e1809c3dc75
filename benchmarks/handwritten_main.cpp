// The hand-written loop as a whole process (issue 15): flies the aerodrome mission once and
// prints its figures as JSON, so that `quadtune-sim`'s whole run (start, mission, report) can be
// timed against the same work done by a plain program.
//
//   ./build/release/benchmarks/quadtune-handwritten
//   {"position_ise": 1421.9…, "position_itae": 6150.5…, "max_tilt_rad": 0.211…}
#include <cstdio>

#include "handwritten_baseline.hpp"

int main() {
  const quadtune::bench::HandwrittenFigures f = quadtune::bench::handwritten_aerodrome();
  std::printf("{\"position_ise\": %.17g, \"position_itae\": %.17g, \"max_tilt_rad\": %.17g}\n",
              f.position_ise, f.position_itae, f.max_tilt_rad);
  return 0;
}
