// A plain hand-written loop of the same model and controller (thesis vehicle, Table 3.3 PID
// with gravity feed-forward and the tilt limit, per-rotor clamp mixer, voltage clamps, RK4 at
// 1 ms), with the ISE, ITAE and peak-tilt metrics, written lean (reciprocals of the constants,
// one secant per evaluation, no hypot, the step's attitude sines and cosines taken once for the
// controller and RK4's first stage, ψd's only when it changes, cos φd as √(1 − sin² φd):
// 12 sincos a step, as many as the missions take): no templates, no Eigen, no metrics
// machinery. It is the yardstick for what the library's abstractions cost (issue 15), not a
// second implementation.
#pragma once

namespace quadtune::bench {

// Flies `aerodrome` for 50 s at 1 ms and returns ISE + ITAE + peak tilt (so that no work is
// elided).
double handwritten_aerodrome();

}  // namespace quadtune::bench
