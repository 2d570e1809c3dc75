// The backstepping design claim (SPEC §4.2, thesis 3.18–3.30): along the synthesis model (3.1)
// the closed loop has V = Σ ½e² + ½z² with V̇ = −Σ (kA e² + kB z²) < 0.
#include <catch2/catch.hpp>
#include <cmath>

#include "quadtune/control/laws/backstepping.hpp"
#include "quadtune/sim/rk4.hpp"

using namespace quadtune;

namespace {

using X12 = Eigen::Matrix<double, 12, 1>;

SynthesisState to_array(const X12& x) {
  SynthesisState s;
  for (int i = 0; i < 12; ++i) s[i] = x[i];
  return s;
}

// The synthesis model (3.1) closed by the backstepping law, with Ω̄ = 0 and smooth references.
struct ClosedSynthesisModel {
  const Backstepping& law;
  const QuadReference& ref;
  SignalSample at(const Signal& s, double t) const { return s.at(t); }
  X12 derivative(double t, const X12& x, const Eigen::Matrix<double, 1, 1>&) const {
    const SynthesisModel& m = law.model();
    const SynthesisState X = to_array(x);
    const VirtualInputs<double> u = law.attitude_altitude_law(
        X, 0.0, ref.phi.at(t), ref.theta.at(t), ref.psi.at(t), ref.z.at(t));
    X12 d;
    d << x[1], m.a1 * x[3] * x[5] + m.a2 * x[1] * std::abs(x[1]) + m.b1 * u.U2,  //
        x[3], m.a4 * x[1] * x[5] + m.a5 * x[3] * std::abs(x[3]) + m.b2 * u.U3,   //
        x[5], m.a7 * x[1] * x[3] + m.a8 * x[5] * std::abs(x[5]) + m.b3 * u.U4,   //
        x[7], 0.0, x[9], 0.0,                                                    //
        x[11], m.a11 * x[11] - kGravity + std::cos(x[0]) * std::cos(x[2]) * u.U1 / m.mass;
    return d;
  }
};

}  // namespace

TEST_CASE("The backstepping Lyapunov function decreases as designed along the synthesis model",
          "[backstepping][lyapunov]") {
  QuadReference ref;
  ref.attitude_mode = true;
  ref.phi = Signal::sine(0.2, 2.0);
  ref.theta = Signal::sine(-0.1, 1.5);
  ref.psi = Signal::sine(0.5, 1.0);
  ref.z = Signal::sine(1.0, 0.5, 0.0, 3.0);
  const Backstepping law(thesis_vehicle(), ref, Backstepping::default_gains());
  const ClosedSynthesisModel model{law, ref};
  X12 x = X12::Zero();
  x[0] = 0.3;   // φ off by 0.3 rad
  x[3] = -0.5;  // θ̇
  x[4] = -0.4;  // ψ
  x[10] = 1.0;  // z 2 m below its reference
  const double dt = 1e-4;
  auto V = [&](double t, const X12& s) {
    return law.lyapunov(to_array(s), ref.phi.at(t), ref.theta.at(t), ref.psi.at(t), ref.z.at(t));
  };
  const double v0 = V(0.0, x);
  double v_prev = v0, worst_rate_error = 0.0;
  bool monotone = true;
  const Eigen::Matrix<double, 1, 1> none = Eigen::Matrix<double, 1, 1>::Zero();
  for (int k = 0; k < 30'000; ++k) {  // 3 s
    const double t = k * dt;
    const X12 next = rk4_step(model, t, x, none, dt);
    const double v_next = V(t + dt, next);
    // Central estimate of V̇ at the midpoint against the design value −Σ(kA e² + kB z²).
    const X12 mid = rk4_step(model, t, x, none, dt / 2);
    const double designed =
        law.lyapunov_rate(to_array(mid), ref.phi.at(t + dt / 2), ref.theta.at(t + dt / 2),
                          ref.psi.at(t + dt / 2), ref.z.at(t + dt / 2));
    const double measured = (v_next - v_prev) / dt;
    worst_rate_error = std::max(worst_rate_error,
                                std::abs(measured - designed) / (std::abs(designed) + 1e-9 * v0));
    monotone = monotone && v_next <= v_prev;
    v_prev = v_next;
    x = next;
  }
  CHECK(monotone);
  CHECK(worst_rate_error < 1e-3);
  CHECK(v_prev < 1e-3 * v0);  // and it has converged
}
