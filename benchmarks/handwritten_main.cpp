// The hand-written loop as a whole process (issue 15): flies the aerodrome mission once and
// prints its figure (ISE + ITAE + peak tilt) as JSON, so that `quadtune-sim`'s whole run (start,
// mission, report) can be timed against the same work done by a plain program.
//
//   ./build/release/benchmarks/quadtune-handwritten     {"handwritten_aerodrome": 1234.5}
#include <cstdio>

#include "handwritten_baseline.hpp"

int main() {
  std::printf("{\"handwritten_aerodrome\": %.17g}\n", quadtune::bench::handwritten_aerodrome());
  return 0;
}
