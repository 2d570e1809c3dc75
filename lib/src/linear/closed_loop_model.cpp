#include "quadtune/linear/closed_loop_model.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <span>
#include <stdexcept>

#include "quadtune/autodiff.hpp"
#include "quadtune/control/registry.hpp"
#include "quadtune/sim/sensed_law.hpp"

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
    case LoopPoint::kRateP:
      return "roll_rate";
    case LoopPoint::kRateQ:
      return "pitch_rate";
    case LoopPoint::kRateR:
      return "yaw_rate";
    case LoopPoint::kVx:
      return "vx";
    case LoopPoint::kVy:
      return "vy";
    case LoopPoint::kVz:
      return "vz";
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
    case LoopPoint::kRateP:
      return "p_sp";
    case LoopPoint::kRateQ:
      return "q_sp";
    case LoopPoint::kRateR:
      return "r_sp";
    case LoopPoint::kVx:
      return "vx_sp";
    case LoopPoint::kVy:
      return "vy_sp";
    case LoopPoint::kVz:
      return "vz_sp";
  }
  return "?";
}

std::vector<LoopPoint> law_loop_points(ControllerKind kind) {
  std::vector<LoopPoint> out(std::begin(kAllLoopPoints), std::end(kAllLoopPoints));
  with_quadrotor_law_entry(kind, [&]<typename Entry>(std::type_identity<Entry>) {
    if constexpr (requires { Entry::template Class<double>::kInnerLoopPoints; })
      if (Entry::template Class<double>::kInnerLoopPoints)
        out.insert(out.end(), std::begin(kInnerLoopPoints), std::end(kInnerLoopPoints));
  });
  return out;
}

namespace {

// The vehicle's sensing and actuation as continuous-time states (sim/sensed_law.hpp): first-order
// gyro and D-term low-passes on p, q, r; the estimate lag on x, y, z, vx, vy, vz, φ, θ, ψ; the
// estimate hold as its mean lag (N − 1) T / 2 on x … vz; the motor delay, rounded to whole
// controller periods as flown, as a second-order Padé approximant per input (q̈ b + q̇ a + q = u,
// output u − 2a q̇ with a = τ/2, b = τ²/12: unit DC gain, the all-pass phase).
struct ContinuousChain {
  double w_gyro = 0.0, w_dterm = 0.0, w_lag = 0.0, w_hold = 0.0;  // [rad/s]; 0: absent
  double a = 0.0, b = 0.0;                                        // Padé coefficients
  int gyro = 0, dterm = 0, lag = 0, hold = 0, pade = 0;           // state counts

  ContinuousChain(const SensingParams& s, double T) {
    if (!s.any()) return;
    const double two_pi = 2.0 * std::numbers::pi;
    if (s.gyro_cutoff_hz > 0.0) w_gyro = two_pi * s.gyro_cutoff_hz, gyro = kRateChannels;
    if (s.dterm_cutoff_hz > 0.0) w_dterm = two_pi * s.dterm_cutoff_hz, dterm = kRateChannels;
    if (s.estimate_lag_s > 0.0) w_lag = 1.0 / s.estimate_lag_s, lag = kEstimateChannels;
    if (const double lag = estimate_hold_lag_s(s, T); lag > 0.0)
      w_hold = 1.0 / lag, hold = kHeldChannels;
    const double tau = delay_periods(s, T) * T;
    if (tau > 0.0) a = tau / 2.0, b = tau * tau / 12.0, pade = 2 * kInputSize;
  }
  int states() const { return gyro + dterm + lag + hold + pade; }
  std::vector<std::string> names() const {
    std::vector<std::string> n;
    for (int j = 0; j < gyro; ++j) n.push_back("gyro_lpf_" + std::string(kStateNames[idx::p + j]));
    for (int j = 0; j < dterm; ++j)
      n.push_back("dterm_lpf_" + std::string(kStateNames[idx::p + j]));
    for (int j = 0; j < lag; ++j) n.push_back("estimate_lag_" + std::string(kStateNames[j]));
    for (int j = 0; j < hold; ++j) n.push_back("estimate_hold_" + std::string(kStateNames[j]));
    for (int i = 0; i < pade / 2; ++i)
      for (int k = 1; k <= 2; ++k)
        n.push_back("delay_" + std::string(kInputNames[i]) + "_" + std::to_string(k));
    return n;
  }
  // The states' values at trim: each filter at its input, the Padé chain at rest at u0.
  std::vector<double> at_trim(const QuadState<double>& x, const QuadInput<double>& u0) const {
    std::vector<double> z;
    for (int j = 0; j < gyro + dterm; ++j) z.push_back(x[idx::p + j % kRateChannels]);
    for (int j = 0; j < lag; ++j) z.push_back(x[j]);
    for (int j = 0; j < hold; ++j) z.push_back(x[j]);
    for (int i = 0; i < pade / 2; ++i) z.insert(z.end(), {u0[i], 0.0});
    return z;
  }
  // What the law sees, and the states' rates (into dz).
  template <typename J>
  QuadState<J> seen(const QuadState<J>& x, const std::vector<J>& z, std::vector<J>& dz) const {
    QuadState<J> m = x;
    dz.assign(z.size(), J(0.0));
    int c = 0;
    for (int j = 0; j < kRateChannels && gyro; ++j, ++c) {
      dz[c] = w_gyro * (x[idx::p + j] - z[c]);
      m[idx::p + j] = z[c];
    }
    for (int j = 0; j < kRateChannels && dterm; ++j, ++c) {
      dz[c] = w_dterm * (m[idx::p + j] - z[c]);
      m[idx::p + j] = z[c];
    }
    for (int j = 0; j < kEstimateChannels && lag; ++j, ++c) {
      dz[c] = w_lag * (x[j] - z[c]);
      m[j] = z[c];
    }
    for (int j = 0; j < kHeldChannels && hold; ++j, ++c) {
      dz[c] = w_hold * (m[j] - z[c]);
      m[j] = z[c];
    }
    return m;
  }
  // The plant's input from the law's, and the Padé states' rates.
  template <typename J>
  QuadInput<J> delayed(const QuadInput<J>& u, const std::vector<J>& z, std::vector<J>& dz) const {
    if (!pade) return u;
    QuadInput<J> out;
    const int c0 = gyro + dterm + lag + hold;
    for (int i = 0; i < kInputSize; ++i) {
      const J& q1 = z[c0 + 2 * i];
      const J& q2 = z[c0 + 2 * i + 1];
      dz[c0 + 2 * i] = q2;
      dz[c0 + 2 * i + 1] = (u[i] - q1 - a * q2) / b;
      out[i] = u[i] - 2.0 * a * q2;
    }
    return out;
  }
};

// The continuous-time model of a law built in ClosedLoopJet at hover: plant states, then the
// law's continuous loop states, then the sensing chain's, then one injection per open point.
// Each is a derivative direction; when there are more than the Jet has, the model is built in
// passes of J::DIMENSION columns.
template <typename Law>
ClosedLoopModel jet_closed_loop(Law& law, const QuadrotorPlant& plant, const HoverTrim& trim,
                                const std::array<double, kLoopPoints>& operating,
                                const QuadInput<double>& u0, const ContinuousChain& chain,
                                const std::vector<LoopPoint>& open) {
  using J = ClosedLoopJet;
  constexpr int kLaw = Law::kContinuousStates;
  const int n_chain = chain.states();
  const int kN = kStateSize + kLaw + n_chain;  // states
  const int m = static_cast<int>(open.size());
  const int cols = kN + m;
  if (m > kLoopPoints) throw std::invalid_argument("closed loop: too many open points");
  ClosedLoopModel out;
  out.open = open;
  out.trim = trim;
  const std::vector<double> z0 = chain.at_trim(trim.state, u0);
  Eigen::MatrixXd jac(kN + m, cols);  // rows: state rates, then returned signals
  Eigen::VectorXd value(kN + m);
  for (int first = 0; first < cols; first += J::DIMENSION) {
    const auto seed = [&](double v, int slot) {
      return slot >= first && slot < first + J::DIMENSION ? J(v, slot - first) : J(v);
    };
    QuadState<J> x;
    for (int i = 0; i < kStateSize; ++i) x[i] = seed(trim.state[i], i);
    law.reset(0.0, x);
    // Every loop state at its hover value (zero: no error to integrate, no tilt to filter, no
    // compensation); the sampled-data-only states keep theirs.
    std::vector<J> ls = law.loop_state();
    for (int i = 0; i < kLaw; ++i) ls[i] = seed(0.0, kStateSize + i);
    law.set_loop_state(ls);
    std::vector<J> z(n_chain), dz;
    for (int c = 0; c < n_chain; ++c) z[c] = seed(z0[c], kStateSize + kLaw + c);
    for (int k = 0; k < m; ++k)
      law.break_loop(open[k], seed(operating[static_cast<int>(open[k])], kN + k));
    const QuadState<J> seen = chain.seen(x, z, dz);
    const QuadInput<J> u = law.update(0.0, seen, 0.0);  // dt = 0: output at the states' values
    const QuadState<J> dx = plant.derivative(0.0, x, chain.delayed(u, z, dz));
    const std::vector<J> dls = law.loop_state_rate();
    const auto row = [&](int r) -> const J& {
      if (r < kStateSize) return dx[r];
      if (r < kStateSize + kLaw) return dls[r - kStateSize];
      if (r < kN) return dz[r - kStateSize - kLaw];
      return law.loop_signal(open[r - kN]);
    };
    const int width = std::min(static_cast<int>(J::DIMENSION), cols - first);
    for (int r = 0; r < kN + m; ++r) {
      const J& f = row(r);
      value[r] = f.a;
      for (int d = 0; d < width; ++d) jac(r, first + d) = f.v[d];
    }
  }
  for (int r = 0; r < kN; ++r)
    out.equilibrium_residual = std::max(out.equilibrium_residual, std::abs(value[r]));
  // A loop state that nothing depends on (a PID integrator with ki = 0) would only add an
  // eigenvalue at 0 that no input reaches and no output sees: it is left out of the model.
  std::vector<int> keep;  // the slots of the states kept
  for (int i = 0; i < kN; ++i) {
    const bool law_state = i >= kStateSize && i < kStateSize + kLaw;
    if (!law_state || (jac.col(i).array() != 0.0).any()) keep.push_back(i);
  }
  const int n = static_cast<int>(keep.size());
  StateSpace& s = out.sys;
  s.A.resize(n, n);
  s.B.resize(n, m);
  s.C.resize(m, n);
  s.D.resize(m, m);
  for (int r = 0; r < n; ++r) {
    for (int c = 0; c < n; ++c) s.A(r, c) = jac(keep[r], keep[c]);
    for (int c = 0; c < m; ++c) s.B(r, c) = jac(keep[r], kN + c);
  }
  for (int k = 0; k < m; ++k) {
    for (int c = 0; c < n; ++c) s.C(k, c) = jac(kN + k, keep[c]);
    for (int c = 0; c < m; ++c) s.D(k, c) = jac(kN + k, kN + c);
  }
  const std::vector<std::string> names = Law::loop_state_names();
  const std::vector<std::string> chain_names = chain.names();
  for (int slot : keep)
    s.state_names.emplace_back(slot < kStateSize          ? std::string(kStateNames[slot])
                               : slot < kStateSize + kLaw ? names[slot - kStateSize]
                                                          : chain_names[slot - kStateSize - kLaw]);
  name_loop_signals(s, open);
  return out;
}

}  // namespace

ClosedLoopModel continuous_closed_loop(const ControllerConfig& controller,
                                       const VehicleParams& nominal, const QuadrotorPlant& plant,
                                       const NamedGains& gains, const HoverPoint& at,
                                       const std::vector<LoopPoint>& open,
                                       double controller_period_s) {
  const HoverTrim trim = hover_trim(plant.params, plant.mass.at(0.0), at.x, at.y, at.z, at.psi);
  const QuadReference ref = hover_reference(at);
  // The operating values of the signals at the open points: one double pass, loops closed.
  std::array<double, kLoopPoints> operating{};
  QuadInput<double> u0;
  with_quadrotor_law(controller, nominal, ref, gains, [&](auto& law) {
    law.reset(0.0, trim.state);
    for (LoopPoint p : kEveryLoopPoint) law.break_loop(p, 0.0);
    u0 = law.update(0.0, trim.state, 0.0);
    for (LoopPoint p : kEveryLoopPoint) operating[static_cast<int>(p)] = law.loop_signal(p);
    return 0;
  });
  std::vector<ClosedLoopJet> g;
  for (const GainSpec& s : gains.specs()) g.emplace_back(s.value);
  return with_quadrotor_law<ClosedLoopJet>(
      controller, nominal, ref, std::span<const ClosedLoopJet>(g), [&](auto& law) {
        using Law = std::remove_reference_t<decltype(law)>;
        const ContinuousChain chain(chain_sensing<Law>(plant.params.sensing), controller_period_s);
        return jet_closed_loop(law, plant, trim, operating, u0, chain, open);
      });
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
