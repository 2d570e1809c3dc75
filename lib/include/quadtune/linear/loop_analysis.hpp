// Everything the linear half of the toolbox says about one gain set of the cascade PID at one
// hover point: trim, open-loop models, the closed loop's eigenvalues, and each loop broken in
// turn (U1 … U4, ux, uy) with its margins and loop transfer; optionally the multi-loop disk
// margin at the plant input (U1 … U4 perturbed together).
//
//   LoopAnalysis a = analyze_pid(thesis_vehicle(), QuadrotorPlant::nominal(thesis_vehicle()),
//                                CascadePid::default_gains(), {}, HoverPoint{});
//   a.loops[1].margins.phase_margin_deg;   // roll, broken at U2
#pragma once

#include <complex>
#include <vector>

#include "quadtune/linear/closed_loop_model.hpp"
#include "quadtune/linear/margins.hpp"
#include "quadtune/sim/mission.hpp"

namespace quadtune {

struct BrokenLoop {
  LoopPoint point = LoopPoint::kU1;
  StateSpace loop_transfer;  // L(s): the loop is 1/(1 + L)
  LoopMargins margins;
};

struct LoopAnalysis {
  OpenLoopModel open_loop;                        // 16 states, voltage inputs
  OpenLoopModel open_loop_ideal;                  // 12 states, rotor-speed inputs
  ClosedLoopModel closed_loop;                    // no loop open
  std::vector<std::complex<double>> eigenvalues;  // of closed_loop.sys.A, by real part (desc.)
  bool stable = false;                            // every eigenvalue in Re < 0
  std::vector<BrokenLoop> loops;  // law_loop_points order: loops[int(p)] is point p's
  DiskMargin multiloop;           // at U1 … U4 together (if asked)
};

struct AnalysisOptions {
  MarginOptions margins;
  bool open_loop_models = true;  // the tuner skips them
  bool multiloop = true;
  // The sampled-data (ZOH) model over the controller period T instead of the continuous-time
  // one: margins at z = e^{jωT}, lower than the continuous ones by about the hold's lag ωT/2.
  bool sampled_data = false;
};

LoopAnalysis analyze_pid(const VehicleParams& nominal, const QuadrotorPlant& plant,
                         const NamedGains& gains, const CascadePidOptions& options,
                         const HoverPoint& at, const AnalysisOptions& o = {});

// The same for any quadrotor law of a mission (adaptive estimates frozen: every gamma.* = 0):
// by exact continuous-time Jet Jacobians of plant + law with the law's loop states
// (continuous_closed_loop), or, with o.sampled_data, as a sampled-data system over the
// controller period (sampled_closed_loop.hpp) whose eigenvalues are reported as continuous
// equivalents ln(z)/T.
LoopAnalysis analyze_mission(const Mission& m, const QuadrotorPlant& plant, const NamedGains& gains,
                             const HoverPoint& at, const AnalysisOptions& o = {});

// Damping ratio −Re λ / |λ| (1 for λ = 0) and natural frequency |λ| of an eigenvalue.
inline double damping_ratio(std::complex<double> l) {
  const double w = std::abs(l);
  return w > 0.0 ? -l.real() / w : 1.0;
}

}  // namespace quadtune
