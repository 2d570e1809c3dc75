// A plain hand-written loop of the same model and controller (thesis vehicle, Table 3.3 PID,
// per-rotor clamp mixer, ISE only): no templates, no Eigen, no metrics machinery. It is
// the yardstick for what the library's abstractions cost, not a second implementation to use.
#pragma once

namespace quadtune::bench {

// Flies `aerodrome` for 50 s at 1 ms and returns the position ISE (so the work is not elided).
double handwritten_aerodrome();

}  // namespace quadtune::bench
