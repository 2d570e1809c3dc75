#include "quadtune/linear/closed_loop_model.hpp"

#include <cassert>
#include <cmath>

#include "quadtune/autodiff.hpp"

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

ClosedLoopModel pid_closed_loop(const VehicleParams& nominal, const QuadrotorPlant& plant,
                                const NamedGains& gains, const CascadePidOptions& options,
                                const HoverPoint& at, const std::vector<LoopPoint>& open) {
  using J = ClosedLoopJet;
  constexpr int kN = kStateSize + CascadePid::kIntegrators;  // 22
  const int m = static_cast<int>(open.size());
  assert(kN + m <= 26);
  ClosedLoopModel out;
  out.open = open;
  out.trim = hover_trim(plant.params, plant.mass.at(0.0), at.x, at.y, at.z, at.psi);
  const QuadReference ref = hover_reference(at);
  // The operating values of the signals at the open points: one double pass, loops closed.
  std::array<double, kLoopPoints> operating{};
  {
    CascadePid pid(nominal, ref, gains, options);
    for (LoopPoint p : kAllLoopPoints) pid.break_loop(p, 0.0);
    pid.update(0.0, out.trim.state, 0.0);
    for (LoopPoint p : kAllLoopPoints) operating[static_cast<int>(p)] = pid.loop_signal(p);
  }
  std::array<J, CascadePid::kGains> g;
  const NamedGains defaults = CascadePid::default_gains();
  for (size_t k = 0; k < g.size(); ++k) g[k] = J(gains.get(defaults.specs()[k].name));
  CascadePidT<J> pid(nominal, ref, g, options);
  QuadState<J> x;
  for (int i = 0; i < kStateSize; ++i) x[i] = J(out.trim.state[i], i);
  std::array<J, CascadePid::kIntegrators> xi;
  for (int i = 0; i < CascadePid::kIntegrators; ++i) xi[i] = J(0.0, kStateSize + i);
  pid.set_integrals(xi);
  for (int k = 0; k < m; ++k) {
    J d(operating[static_cast<int>(open[k])], kN + k);
    pid.break_loop(open[k], d);
  }
  const QuadInput<J> u = pid.update(0.0, x, 0.0);  // dt = 0: output at the integrators' values
  const QuadState<J> dx = plant.derivative(0.0, x, u);
  const std::array<J, CascadePid::kIntegrators> dxi = pid.integrated_errors();
  // An integrator with ki = 0 acts on nothing: it would only add an eigenvalue at 0 that no
  // input reaches and no output sees. It is left out of the model.
  std::vector<int> keep;  // Jet slots of the states kept
  for (int i = 0; i < kStateSize; ++i) keep.push_back(i);
  const char* names[] = {"int_x", "int_y", "int_z", "int_roll", "int_pitch", "int_yaw"};
  for (int i = 0; i < CascadePid::kIntegrators; ++i)
    if (g[3 * i + 1].a != 0.0) keep.push_back(kStateSize + i);
  const int n = static_cast<int>(keep.size());
  StateSpace& s = out.sys;
  s.A.resize(n, n);
  s.B.resize(n, m);
  s.C.resize(m, n);
  s.D.resize(m, m);
  for (int r = 0; r < n; ++r) {
    const int slot = keep[r];
    const J& f = slot < kStateSize ? dx[slot] : dxi[slot - kStateSize];
    out.equilibrium_residual = std::max(out.equilibrium_residual, std::abs(f.a));
    for (int c = 0; c < n; ++c) s.A(r, c) = f.v[keep[c]];
    for (int c = 0; c < m; ++c) s.B(r, c) = f.v[kN + c];
  }
  for (int k = 0; k < m; ++k) {
    const J& y = pid.loop_signal(open[k]);
    for (int c = 0; c < n; ++c) s.C(k, c) = y.v[keep[c]];
    for (int c = 0; c < m; ++c) s.D(k, c) = y.v[kN + c];
  }
  for (int slot : keep)
    s.state_names.emplace_back(slot < kStateSize ? std::string(kStateNames[slot])
                                                 : std::string(names[slot - kStateSize]));
  name_loop_signals(s, open);
  return out;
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
