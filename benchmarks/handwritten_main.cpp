// The hand-written loop as a whole process: flies the aerodrome mission once and
// prints its figures as JSON, so that `quadtune-sim`'s whole run (start, mission, report) can be
// timed against the same work done by a plain program. With --gains-as-data it flies the loop
// whose 18 gains are data and whose six loops all integrate (handwritten_baseline.hpp).
//
//   ./build/release/benchmarks/quadtune-handwritten [--gains-as-data]
//   {"position_ise": 1421.9…, "position_itae": 6150.5…, "max_tilt_rad": 0.211…}
#include <cstdio>
#include <cstring>

#include "handwritten_baseline.hpp"

int main(int argc, char** argv) {
  namespace bench = quadtune::bench;
  if (argc > 2 || (argc == 2 && std::strcmp(argv[1], "--gains-as-data") != 0)) {
    std::fprintf(stderr, "usage: quadtune-handwritten [--gains-as-data]\n");
    return 2;
  }
  const bench::HandwrittenFigures f = argc == 2
                                          ? bench::handwritten_aerodrome(bench::HandwrittenGains{})
                                          : bench::handwritten_aerodrome();
  std::printf("{\"position_ise\": %.17g, \"position_itae\": %.17g, \"max_tilt_rad\": %.17g}\n",
              f.position_ise, f.position_itae, f.max_tilt_rad);
  return 0;
}
