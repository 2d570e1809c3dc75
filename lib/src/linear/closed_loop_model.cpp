#include "quadtune/linear/closed_loop_model.hpp"

#include <cmath>
#include <span>
#include <stdexcept>

#include "quadtune/autodiff.hpp"
#include "quadtune/control/registry.hpp"

namespace quadtune {

std::string_view loop_name(LoopPoint p) {
  switch (p) {
    case LoopPoint::kU1:
      return "z";
    case LoopPoint::kU2:
      return "roll";
    case LoopPoint::kU3:
      return "pitch";
    case LoopPoint::kU4:
      return "yaw";
    case LoopPoint::kUx:
      return "x";
    case LoopPoint::kUy:
      return "y";
  }
  return "?";
}

std::string_view break_point_name(LoopPoint p) {
  switch (p) {
    case LoopPoint::kU1:
      return "U1";
    case LoopPoint::kU2:
      return "U2";
    case LoopPoint::kU3:
      return "U3";
    case LoopPoint::kU4:
      return "U4";
    case LoopPoint::kUx:
      return "ux";
    case LoopPoint::kUy:
      return "uy";
  }
  return "?";
}

namespace {

// The continuous-time model of a law built in ClosedLoopJet at hover: plant states, then the
// law's continuous loop states, then one injection per open point, each a derivative direction.
template <typename Law>
ClosedLoopModel jet_closed_loop(Law& law, const QuadrotorPlant& plant, const HoverTrim& trim,
                                const std::array<double, kLoopPoints>& operating,
                                const std::vector<LoopPoint>& open) {
  using J = ClosedLoopJet;
  constexpr int kLaw = Law::kContinuousStates;
  constexpr int kN = kStateSize + kLaw;
  const int m = static_cast<int>(open.size());
  if (kN + m > J::DIMENSION) throw std::invalid_argument("closed loop: too many open points");
  ClosedLoopModel out;
  out.open = open;
  out.trim = trim;
  QuadState<J> x;
  for (int i = 0; i < kStateSize; ++i) x[i] = J(trim.state[i], i);
  law.reset(0.0, x);
  // Every loop state at its hover value (zero: no error to integrate, no tilt to filter, no
  // compensation); the sampled-data-only states keep theirs.
  std::vector<J> ls = law.loop_state();
  for (int i = 0; i < kLaw; ++i) ls[i] = J(0.0, kStateSize + i);
  law.set_loop_state(ls);
  for (int k = 0; k < m; ++k)
    law.break_loop(open[k], J(operating[static_cast<int>(open[k])], kN + k));
  const QuadInput<J> u = law.update(0.0, x, 0.0);  // dt = 0: output at the loop states' values
  const QuadState<J> dx = plant.derivative(0.0, x, u);
  const std::vector<J> dls = law.loop_state_rate();
  // A loop state that nothing depends on (a PID integrator with ki = 0) would only add an
  // eigenvalue at 0 that no input reaches and no output sees: it is left out of the model.
  auto row = [&](int slot) -> const J& {
    return slot < kStateSize ? dx[slot] : dls[slot - kStateSize];
  };
  std::vector<int> keep;  // Jet slots of the states kept
  for (int i = 0; i < kStateSize; ++i) keep.push_back(i);
  for (int i = kStateSize; i < kN; ++i) {
    bool used = false;
    for (int r = 0; r < kN && !used; ++r) used = row(r).v[i] != 0.0;
    for (int k = 0; k < m && !used; ++k) used = law.loop_signal(open[k]).v[i] != 0.0;
    if (used) keep.push_back(i);
  }
  const int n = static_cast<int>(keep.size());
  StateSpace& s = out.sys;
  s.A.resize(n, n);
  s.B.resize(n, m);
  s.C.resize(m, n);
  s.D.resize(m, m);
  for (int r = 0; r < n; ++r) {
    const J& f = row(keep[r]);
    out.equilibrium_residual = std::max(out.equilibrium_residual, std::abs(f.a));
    for (int c = 0; c < n; ++c) s.A(r, c) = f.v[keep[c]];
    for (int c = 0; c < m; ++c) s.B(r, c) = f.v[kN + c];
  }
  for (int k = 0; k < m; ++k) {
    const J& y = law.loop_signal(open[k]);
    for (int c = 0; c < n; ++c) s.C(k, c) = y.v[keep[c]];
    for (int c = 0; c < m; ++c) s.D(k, c) = y.v[kN + c];
  }
  const std::vector<std::string> names = Law::loop_state_names();
  for (int slot : keep)
    s.state_names.emplace_back(slot < kStateSize ? std::string(kStateNames[slot])
                                                 : names[slot - kStateSize]);
  name_loop_signals(s, open);
  return out;
}

}  // namespace

ClosedLoopModel continuous_closed_loop(const ControllerConfig& controller,
                                       const VehicleParams& nominal, const QuadrotorPlant& plant,
                                       const NamedGains& gains, const HoverPoint& at,
                                       const std::vector<LoopPoint>& open) {
  const HoverTrim trim = hover_trim(plant.params, plant.mass.at(0.0), at.x, at.y, at.z, at.psi);
  const QuadReference ref = hover_reference(at);
  // The operating values of the signals at the open points: one double pass, loops closed.
  std::array<double, kLoopPoints> operating{};
  with_quadrotor_law(controller, nominal, ref, gains, [&](auto& law) {
    law.reset(0.0, trim.state);
    for (LoopPoint p : kAllLoopPoints) law.break_loop(p, 0.0);
    law.update(0.0, trim.state, 0.0);
    for (LoopPoint p : kAllLoopPoints) operating[static_cast<int>(p)] = law.loop_signal(p);
    return 0;
  });
  std::vector<ClosedLoopJet> g;
  for (const GainSpec& s : gains.specs()) g.emplace_back(s.value);
  return with_quadrotor_law<ClosedLoopJet>(
      controller, nominal, ref, std::span<const ClosedLoopJet>(g),
      [&](auto& law) { return jet_closed_loop(law, plant, trim, operating, open); });
}

ClosedLoopModel pid_closed_loop(const VehicleParams& nominal, const QuadrotorPlant& plant,
                                const NamedGains& gains, const CascadePidOptions& options,
                                const HoverPoint& at, const std::vector<LoopPoint>& open) {
  ControllerConfig c;
  c.kind = ControllerKind::kPid;
  c.pid = options;
  c.drive = options.drive;
  return continuous_closed_loop(c, nominal, plant, gains, at, open);
}

void name_loop_signals(StateSpace& s, const std::vector<LoopPoint>& open) {
  for (LoopPoint p : open) {
    std::string name(break_point_name(p));
    s.input_names.push_back(name);
    s.input_names.back().append("_injected");
    s.output_names.push_back(name);
    s.output_names.back().append("_returned");
  }
}

StateSpace loop_transfer(const ClosedLoopModel& m) {
  StateSpace L = m.sys;
  L.C = -m.sys.C;
  L.D = -m.sys.D;
  return L;
}

}  // namespace quadtune
