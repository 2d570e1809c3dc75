// The closed loop of plant, rotor-speed loop and any quadrotor law linearized about hover as a
// sampled-data system (quadtune-linearize --sampled): x[k+1] = A x[k] + B d[k] over one
// controller period T (RK4 of the plant with the law's output held), with the law's own loop
// states (integrators, command filters, compensators, the adaptive law's previous output)
// appended to the 16 plant states. The Jacobians are central differences of the one-step map;
// the default, continuous-time model (closed_loop_model.hpp) is exact by Jet. The frequency
// response of these models is G(e^{jωT}), up to the Nyquist frequency π/T.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "quadtune/linear/closed_loop_model.hpp"
#include "quadtune/sim/rk4.hpp"

namespace quadtune {

// `at_trim` is the law after reset() and one update() at the trim state (its loop states
// settled); `open` as in pid_closed_loop.
template <typename Controller>
ClosedLoopModel sampled_closed_loop(const QuadrotorPlant& plant, const Controller& at_trim,
                                    const HoverTrim& trim, double period_s,
                                    const std::vector<LoopPoint>& open) {
  ClosedLoopModel out;
  out.trim = trim;
  out.open = open;
  const int m = static_cast<int>(open.size());
  const std::vector<double> s0 = at_trim.loop_state();
  const int ns = static_cast<int>(s0.size()), n = kStateSize + ns;
  const double t = 1.0;  // the reference is constant: any time after the first tick
  // Operating values of the signals at the open points.
  std::vector<double> d0(m, 0.0);
  {
    Controller c = at_trim;
    for (LoopPoint p : kEveryLoopPoint) c.break_loop(p, 0.0);
    c.update(t, trim.state, period_s);
    for (int k = 0; k < m; ++k) d0[k] = c.loop_signal(open[k]);
  }
  Eigen::VectorXd X0(n);
  X0.head(kStateSize) = trim.state;
  for (int i = 0; i < ns; ++i) X0[kStateSize + i] = s0[i];
  // One period from (X, d): the next X and the signals returned at the open points.
  auto step = [&](const Eigen::VectorXd& X, const std::vector<double>& d, Eigen::VectorXd* next,
                  Eigen::VectorXd* returned) {
    Controller c = at_trim;
    c.set_loop_state(std::vector<double>(X.data() + kStateSize, X.data() + n));
    for (int k = 0; k < m; ++k) c.break_loop(open[k], d[k]);
    const QuadState<double> x = X.head(kStateSize);
    const QuadInput<double> u = c.update(t, x, period_s);
    const QuadState<double> x1 = rk4_step(plant, t, x, u, period_s);
    const std::vector<double> s1 = c.loop_state();
    next->resize(n);
    next->head(kStateSize) = x1;
    for (int i = 0; i < ns; ++i) (*next)[kStateSize + i] = s1[i];
    returned->resize(m);
    for (int k = 0; k < m; ++k) (*returned)[k] = c.loop_signal(open[k]);
  };
  StateSpace& s = out.sys;
  s.sample_time_s = period_s;
  s.A.resize(n, n);
  s.B.resize(n, m);
  s.C.resize(m, n);
  s.D.resize(m, m);
  Eigen::VectorXd up, down, yu, yd;
  step(X0, d0, &up, &yu);
  out.equilibrium_residual = (up - X0).cwiseAbs().maxCoeff() / period_s;  // as a rate
  for (int j = 0; j < n + m; ++j) {
    Eigen::VectorXd Xp = X0, Xm = X0;
    std::vector<double> dp = d0, dm = d0;
    double h;
    if (j < n) {
      h = 1e-6 * std::max(1.0, std::abs(X0[j]));
      Xp[j] += h;
      Xm[j] -= h;
    } else {
      h = 1e-6 * std::max(1.0, std::abs(d0[j - n]));
      dp[j - n] += h;
      dm[j - n] -= h;
    }
    step(Xp, dp, &up, &yu);
    step(Xm, dm, &down, &yd);
    const Eigen::VectorXd dx = (up - down) / (2.0 * h), dy = (yu - yd) / (2.0 * h);
    if (j < n) {
      s.A.col(j) = dx;
      s.C.col(j) = dy;
    } else {
      s.B.col(j - n) = dx;
      s.D.col(j - n) = dy;
    }
  }
  for (int i = 0; i < kStateSize; ++i) s.state_names.emplace_back(kStateNames[i]);
  for (int i = 0; i < ns; ++i) s.state_names.push_back("law_state_" + std::to_string(i + 1));
  // A loop state that nothing depends on (a PID integrator with ki = 0: its column is zero but
  // for its own 1) would only add an eigenvalue at z = 1 that no output sees, and round-off
  // puts it a hair outside the unit circle: it is left out, as in the continuous model.
  std::vector<int> keep;
  for (int j = 0; j < n; ++j) {
    bool used = j < kStateSize || (s.C.col(j).array() != 0.0).any();
    for (int r = 0; r < n && !used; ++r) used = r != j && s.A(r, j) != 0.0;
    if (used) keep.push_back(j);
  }
  if (static_cast<int>(keep.size()) < n) {
    StateSpace k = s;
    const int nk = static_cast<int>(keep.size());
    k.A.resize(nk, nk);
    k.B.resize(nk, m);
    k.C.resize(m, nk);
    k.state_names.clear();
    for (int r = 0; r < nk; ++r) {
      for (int c = 0; c < nk; ++c) k.A(r, c) = s.A(keep[r], keep[c]);
      k.B.row(r) = s.B.row(keep[r]);
      k.state_names.push_back(s.state_names[keep[r]]);
    }
    for (int c = 0; c < nk; ++c) k.C.col(c) = s.C.col(keep[c]);
    s = std::move(k);
  }
  name_loop_signals(s, open);
  return out;
}

}  // namespace quadtune
