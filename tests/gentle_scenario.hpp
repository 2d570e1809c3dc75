// A gentle 3 s manoeuvre that keeps every limit inactive (no clamps, no allocation cuts), so
// that costs are smooth in the gains and central differences are a fair oracle for gradients.
#pragma once

#include "quadtune/reference/scenario.hpp"

namespace quadtune::testing {

inline Scenario gentle() {
  Scenario s;
  s.name = "gentle";
  s.duration_s = 3.0;
  s.reference.x = Signal::sine(0.3, 0.5);
  s.reference.y = Signal::sine(0.1, 0.4, 1.0);
  s.reference.z = Signal::constant(0.02);
  s.reference.psi = Signal::sine(0.002, 1.0);
  return s;
}

}  // namespace quadtune::testing
