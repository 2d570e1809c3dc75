// A plain hand-written loop of the library's default PID mission (thesis vehicle, Table 3.3 PID
// with the tilt-compensated gravity feed-forward, the tilt limit, every output clamped to what
// the rotors give, conditional-integration anti-windup on the altitude integral, the prioritized
// mixer, the rotor speed loop and voltage clamps, RK4 at 1 ms: SPEC §4), with the ISE, ITAE and
// peak-tilt metrics, written lean (reciprocals of the constants, one secant per evaluation, no
// hypot, the step's attitude sines and cosines taken once for the controller and RK4's first
// stage, the stages' stepped from them, ψd's only when it changes, cos φd as √(1 − sin² φd), no
// integrals for the loops Table 3.3 gives none): no templates, no Eigen, no metrics machinery.
// It is the yardstick for what the library's abstractions cost, and an independent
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

// One loop's PID gains (the library's kp, ki, kd of that loop).
struct HandwrittenPid {
  double kp = 0.0, ki = 0.0, kd = 0.0;
};
// The 18 gains of the cascade, Table 3.3's by default (CascadePid::default_gains()).
struct HandwrittenGains {
  HandwrittenPid x{0.07, 0.0, 0.5}, y{0.1, 0.0, 0.7}, z{18.0, 8.0, 12.0};
  HandwrittenPid roll{1.0, 0.0, 0.8}, pitch{0.5, 0.0, 4.0}, yaw{1.2, 0.0, 1.2};
};

// Flies `aerodrome` for 50 s at 1 ms with Table 3.3's gains written into the code: the
// yardstick (`Handwritten`).
HandwrittenFigures handwritten_aerodrome();
// The same loop with its gains as data and an integral (with anti-windup) on all six loops, as a
// loop that flies whatever gains a tuner hands it must be (`HandwrittenGainsAsData`): what of
// the missions' gap to the yardstick is the gains being data, not the library.
HandwrittenFigures handwritten_aerodrome(const HandwrittenGains& gains);

}  // namespace quadtune::bench
