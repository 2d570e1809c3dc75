// A plain hand-written loop of the library's default PID mission (thesis vehicle, Table 3.3 PID
// with the tilt-compensated gravity feed-forward, the tilt limit, every output clamped to what
// the rotors give, conditional-integration anti-windup on the altitude integral, the prioritized
// mixer, the rotor speed loop and voltage clamps, RK4 at 1 ms: SPEC §4), with the ISE, ITAE and
// peak-tilt metrics, written lean (reciprocals of the constants, one secant per evaluation, no
// hypot, the step's attitude sines and cosines taken once for the controller and RK4's first
// stage, the stages' stepped from them, ψd's only when it changes, cos φd as √(1 − sin² φd), no
// integrals for the loops Table 3.3 gives none): no templates, no Eigen, no metrics machinery.
// It is the yardstick for what the library's abstractions cost (issue 15), and an independent
// second implementation of that one mission: tests/handwritten_yardstick_test.cpp holds its
// figures to `run_mission`'s.
#pragma once

namespace quadtune::bench {

struct HandwrittenFigures {
  double position_ise = 0.0;   // [m² s]
  double position_itae = 0.0;  // [m s²]
  double max_tilt_rad = 0.0;   // peak angle of the thrust axis from vertical
  double sum() const { return position_ise + position_itae + max_tilt_rad; }
};

// Flies `aerodrome` for 50 s at 1 ms.
HandwrittenFigures handwritten_aerodrome();

}  // namespace quadtune::bench
