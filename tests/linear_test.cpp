// Issue 5: linear models about hover against the physics, against central differences of the
// nonlinear model, and against the nonlinear simulation.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include <unsupported/Eigen/MatrixFunctions>

#include "quadtune/control/laws/backstepping.hpp"
#include "quadtune/linear/loop_analysis.hpp"
#include "quadtune/linear/sampled_closed_loop.hpp"
#include "quadtune/sim/closed_loop.hpp"

using namespace quadtune;

namespace {

const VehicleParams kV = thesis_vehicle();

// The closed loop of plant + PID as a double function of (x, ξ) (the oracle for the Jet
// Jacobian): dt = 0 output at the integrators, ξ̇ = the integrated errors.
Eigen::VectorXd closed_loop_rate(const Eigen::VectorXd& X, const NamedGains& g) {
  QuadReference ref;
  const QuadrotorPlant plant = QuadrotorPlant::nominal(kV);
  CascadePid pid(kV, ref, g);
  std::array<double, 6> xi{};
  for (int i = 0; i < 6; ++i) xi[i] = X[16 + i];
  pid.set_integrals(xi);
  const QuadState<double> x = X.head<16>();
  const QuadInput<double> u = pid.update(0.0, x, 0.0);
  Eigen::VectorXd out(22);
  out.head<16>() = plant.derivative(0.0, x, u);
  const auto e = pid.integrated_errors();
  for (int i = 0; i < 6; ++i) out[16 + i] = e[i];
  return out;
}

// Table 3.3 with every ki non-zero, so that all six integrators are states.
NamedGains all_integrators() {
  NamedGains g = CascadePid::default_gains();
  for (const char* n : {"x.ki", "y.ki", "U2.ki", "U3.ki", "U4.ki"}) g.set(n, 0.01);
  return g;
}

}  // namespace

TEST_CASE("Hover Jacobians are the physics of SPEC §2", "[linear]") {
  const QuadrotorPlant plant = QuadrotorPlant::nominal(kV);
  const OpenLoopModel m = open_loop_model(plant, HoverPoint{1.0, 2.0, 5.0, 0.0});
  const Eigen::MatrixXd& A = m.sys.A;
  CHECK(m.equilibrium_residual < 1e-9);
  CHECK(A.rows() == 16);
  // ẍ = (cφ sθ cψ + sφ sψ) U1/m, ÿ = (cφ sθ sψ − sφ cψ) U1/m with U1 = m g at hover, ψ = 0.
  CHECK(A(idx::vx, idx::theta) == Approx(kGravity).epsilon(1e-12));
  CHECK(A(idx::vy, idx::phi) == Approx(-kGravity).epsilon(1e-12));
  CHECK(A(idx::vx, idx::phi) == Approx(0.0).margin(1e-12));
  // Position drag −Kfd v/m: zero at rest; the rotor: ∂ω̇/∂ω = −(β1 + 2 β2 ωh) = −1/τ with
  // τ = 91 ms at hover (SPEC §3), ∂ω̇/∂V = b.
  const double tau = 1.0 / (kV.motor.beta1 + 2.0 * kV.motor.beta2 * m.trim.rotor_speed_rad_s);
  CHECK(A(idx::w1, idx::w1) == Approx(-1.0 / tau).epsilon(1e-12));
  CHECK(tau == Approx(0.091).epsilon(1e-2));
  CHECK(m.sys.B(idx::w1 + 1, 1) == Approx(kV.motor.b).epsilon(1e-12));
  // At ψ = π/2 the roles of φ and θ swap: ẍ = sφ U1/m.
  const OpenLoopModel turned = open_loop_model(plant, HoverPoint{0, 0, 0, 1.5707963267948966});
  CHECK(turned.sys.A(idx::vx, idx::phi) == Approx(kGravity).epsilon(1e-9));
  // Ideal rotors, inputs ω: ∂ṗ/∂ω3 = d ∂U2/∂ω3 / Ix = 2 d Kp ωh / Ix (U2 = Kp(ω3² − ω1²)), and
  // ∂v̇z/∂ωi = 2 Kp ωh / m.
  const OpenLoopModel ideal = open_loop_model(plant, HoverPoint{}, true);
  REQUIRE(ideal.sys.A.rows() == 12);
  const double wh = ideal.trim.rotor_speed_rad_s;
  const double dU2 = 2.0 * kV.lift_coefficient * wh;
  CHECK(ideal.sys.B(idx::p, 2) == Approx(kV.arm_length * dU2 / kV.Ix).epsilon(1e-12));
  CHECK(ideal.sys.B(idx::p, 0) == Approx(-kV.arm_length * dU2 / kV.Ix).epsilon(1e-12));
  CHECK(ideal.sys.B(idx::vz, 3) == Approx(dU2 / kV.mass).epsilon(1e-12));
}

TEST_CASE("The closed-loop Jacobian equals central differences of the nonlinear loop",
          "[linear][autodiff]") {
  const NamedGains g = all_integrators();
  const ClosedLoopModel m =
      pid_closed_loop(kV, QuadrotorPlant::nominal(kV), g, {}, HoverPoint{}, {});
  REQUIRE(m.sys.A.rows() == 22);
  CHECK(m.equilibrium_residual < 1e-9);
  Eigen::VectorXd X0 = Eigen::VectorXd::Zero(22);
  X0.head<16>() = m.trim.state;
  double worst = 0.0;
  for (int c = 0; c < 22; ++c) {
    const double h = 1e-6 * std::max(1.0, std::abs(X0[c]));
    Eigen::VectorXd up = X0, down = X0;
    up[c] += h;
    down[c] -= h;
    const Eigen::VectorXd fd = (closed_loop_rate(up, g) - closed_loop_rate(down, g)) / (2 * h);
    for (int r = 0; r < 22; ++r) {
      const double scale = std::max(1.0, std::abs(fd[r]));
      worst = std::max(worst, std::abs(m.sys.A(r, c) - fd[r]) / scale);
    }
  }
  INFO("worst scaled difference " << worst);
  CHECK(worst < 1e-6);
  // Integrators with ki = 0 act on nothing and are left out: Table 3.3 has one (U1.ki = 8).
  const ClosedLoopModel table = pid_closed_loop(kV, QuadrotorPlant::nominal(kV),
                                                CascadePid::default_gains(), {}, HoverPoint{}, {});
  CHECK(table.sys.A.rows() == 17);
  CHECK(table.sys.state_names.back() == "int_z");
}

TEST_CASE("Table 3.3's x loop grows slowly, as SPEC §4.1 says, at the rate the eigenvalues give",
          "[linear][pid]") {
  const LoopAnalysis a =
      analyze_pid(kV, QuadrotorPlant::nominal(kV), CascadePid::default_gains(), {}, HoverPoint{});
  REQUIRE_FALSE(a.stable);
  const std::complex<double> l = a.eigenvalues.front();  // largest real part
  INFO("least stable eigenvalue " << l);
  CHECK(l.real() > 0.0);
  CHECK(l.real() < 0.02);                                    // slow: a time constant of minutes
  CHECK(std::abs(l.imag()) == Approx(0.784).epsilon(1e-2));  // ~8 s period
  // Only that pair is unstable, and breaking the x loop shows a phase margin just below 0 at the
  // same frequency.
  CHECK(a.eigenvalues[2].real() < 0.0);
  const LoopMargins& x = a.loops[4].margins;
  CHECK(a.loops[4].point == LoopPoint::kUx);
  CHECK(x.phase_margin_deg < 0.0);
  CHECK(x.phase_margin_deg > -5.0);
  CHECK(x.gain_crossover_rad_s == Approx(std::abs(l.imag())).epsilon(2e-2));
  // The nonlinear simulation: hover with x 1 cm off; successive peaks of x(t) over 60–200 s
  // grow as exp(Re λ · period) and come every 2π/Im λ.
  Scenario s;
  s.duration_s = 200.0;
  s.initial.position = {0.01, 0.0, 0.0};
  const QuadrotorPlant plant = make_plant(kV, s);
  CascadePid pid(kV, s.reference, CascadePid::default_gains());
  QuadState<double> x0 = initial_state(plant, s);
  std::vector<std::pair<double, double>> peaks;
  double prev2 = 0.0, prev1 = 0.0, t_prev = 0.0;
  pid.reset(0.0, x0);
  SimulationOptions o;
  run_closed_loop(plant, pid, x0, s.duration_s, o,
                  [&](double t, const QuadState<double>& st, const QuadInput<double>&, double) {
                    const double v = st[idx::x];
                    if (t > 60.0 && prev1 > prev2 && prev1 >= v && prev1 > 0.0)
                      peaks.push_back({t_prev, prev1});
                    prev2 = prev1;
                    prev1 = v;
                    t_prev = t;
                    return FailureKind::kNone;
                  });
  REQUIRE(peaks.size() >= 10);
  const auto& first = peaks.front();
  const auto& last = peaks.back();
  const double periods = static_cast<double>(peaks.size() - 1);
  const double period = (last.first - first.first) / periods;
  const double growth = std::log(last.second / first.second) / (last.first - first.first);
  INFO("simulated period " << period << " s, growth " << growth << " 1/s");
  CHECK(period == Approx(2.0 * std::numbers::pi / std::abs(l.imag())).epsilon(5e-3));
  CHECK(growth == Approx(l.real()).epsilon(5e-2));
}

TEST_CASE("The linear closed loop follows the nonlinear one after a small perturbation",
          "[linear]") {
  // A 0.02 rad roll and 0.1 m/s climb from hover; the linear model integrated by the same RK4.
  const NamedGains g = all_integrators();
  const QuadrotorPlant plant = QuadrotorPlant::nominal(kV);
  const ClosedLoopModel m = pid_closed_loop(kV, plant, g, {}, HoverPoint{}, {});
  QuadReference ref;
  CascadePid pid(kV, ref, g);
  QuadState<double> x = m.trim.state;
  x[idx::phi] += 0.02;
  x[idx::vz] += 0.1;
  Eigen::VectorXd dX = Eigen::VectorXd::Zero(22);
  dX[idx::phi] = 0.02;
  dX[idx::vz] = 0.1;
  const double dt = 1e-3, T = 3.0;
  pid.reset(0.0, x);
  SimulationOptions o;
  double worst = 0.0, peak = 0.0;
  long k = 0;
  run_closed_loop(plant, pid, x, T, o,
                  [&](double, const QuadState<double>& st, const QuadInput<double>&, double h) {
                    const Eigen::VectorXd nonlinear = st - m.trim.state;
                    for (int i : {idx::phi, idx::p, idx::z, idx::vz, idx::y}) {
                      worst = std::max(worst, std::abs(nonlinear[i] - dX[i]));
                      peak = std::max(peak, std::abs(dX[i]));
                    }
                    if (h > 0.0) {  // RK4 step of the linear model
                      const Eigen::VectorXd k1 = m.sys.A * dX, k2 = m.sys.A * (dX + 0.5 * h * k1),
                                            k3 = m.sys.A * (dX + 0.5 * h * k2),
                                            k4 = m.sys.A * (dX + h * k3);
                      dX += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
                    }
                    ++k;
                    return FailureKind::kNone;
                  });
  INFO("worst difference " << worst << " against a peak deviation of " << peak);
  CHECK(k == std::lround(T / dt) + 1);
  // Second-order terms of the perturbation and the 1 ms sample-and-hold of the PID: measured
  // 2.2 % of the peak deviation over 3 s.
  CHECK(worst < 0.03 * peak);
}

TEST_CASE("Sampled-data and continuous PID models agree, up to the zero-order hold",
          "[linear][sampled]") {
  const QuadrotorPlant plant = QuadrotorPlant::nominal(kV);
  const NamedGains g = CascadePid::default_gains();
  QuadReference ref;
  CascadePid pid(kV, ref, g);  // its integrators are its loop states (loop_state())
  const double T = 1e-3;
  const HoverTrim trim = hover_trim(kV, kV.mass);
  pid.reset(0.0, trim.state);
  pid.update(0.0, trim.state, T);
  const ClosedLoopModel d = sampled_closed_loop(plant, pid, trim, T, {});
  CHECK(d.equilibrium_residual < 1e-8);
  // The slowly growing x pair: continuous λ against ln(z)/T of the one-step map.
  const LoopAnalysis c = analyze_pid(kV, plant, g, {}, HoverPoint{});
  const Eigen::VectorXcd z = Eigen::EigenSolver<Eigen::MatrixXd>(d.sys.A, false).eigenvalues();
  std::complex<double> best = 0.0;
  for (int i = 0; i < z.size(); ++i) {
    const std::complex<double> l = std::log(z[i]) / T;
    if (std::abs(l - c.eigenvalues.front()) < std::abs(best - c.eigenvalues.front())) best = l;
  }
  CHECK(best.real() == Approx(c.eigenvalues.front().real()).epsilon(2e-2));
  CHECK(std::abs(best.imag()) == Approx(std::abs(c.eigenvalues.front().imag())).epsilon(1e-3));
  // Margins: the hold delays by T/2, a phase lag of ω T/2 at the crossover — negligible for the
  // x loop (0.78 rad/s), about 3° for the pitch loop (109 rad/s).
  for (LoopPoint p : {LoopPoint::kUx, LoopPoint::kU3}) {
    const LoopMargins s =
        loop_margins(loop_transfer(sampled_closed_loop(plant, pid, trim, T, {p})));
    const LoopMargins& m = c.loops[static_cast<int>(p)].margins;
    const double lag_deg = m.gain_crossover_rad_s * T / 2.0 * 180.0 / std::numbers::pi;
    INFO(loop_name(p) << ": continuous PM " << m.phase_margin_deg << ", sampled "
                      << s.phase_margin_deg << ", expected lag " << lag_deg);
    CHECK(s.gain_crossover_rad_s == Approx(m.gain_crossover_rad_s).epsilon(2e-2));
    CHECK(m.phase_margin_deg - s.phase_margin_deg == Approx(lag_deg).epsilon(0.25).margin(0.05));
  }
}

TEST_CASE("The sampled backstepping model follows the nonlinear simulation", "[linear][sampled]") {
  const QuadrotorPlant plant = QuadrotorPlant::nominal(kV);
  QuadReference ref;
  const NamedGains g = Backstepping::default_gains();
  const double T = 1e-3;
  const HoverTrim trim = hover_trim(kV, kV.mass);
  Backstepping c0(kV, ref, g);
  c0.reset(0.0, trim.state);
  c0.update(0.0, trim.state, T);
  const ClosedLoopModel m = sampled_closed_loop(plant, c0, trim, T, {});
  CHECK(m.equilibrium_residual < 1e-8);
  const int n = m.sys.states();
  CHECK(n == 20);  // 16 plant states + the φd, θd command filters
  // A 0.02 rad roll and a 0.1 m/s climb: 2 s of the nonlinear loop against x[k+1] = A x[k].
  Backstepping c = c0;
  QuadState<double> x = trim.state;
  x[idx::phi] += 0.02;
  x[idx::vz] += 0.1;
  Eigen::VectorXd dX = Eigen::VectorXd::Zero(n);
  dX[idx::phi] = 0.02;
  dX[idx::vz] = 0.1;
  double worst = 0.0, peak = 0.0;
  for (int k = 0; k < 2000; ++k) {
    const QuadInput<double> u = c.update(1.0 + k * T, x, T);
    x = rk4_step(plant, 1.0 + k * T, x, u, T);
    dX = m.sys.A * dX;
    for (int i : {idx::phi, idx::p, idx::z, idx::vz, idx::y}) {
      worst = std::max(worst, std::abs(x[i] - trim.state[i] - dX[i]));
      peak = std::max(peak, std::abs(dX[i]));
    }
  }
  INFO("worst difference " << worst << " against a peak of " << peak);
  CHECK(worst < 0.02 * peak);  // second-order terms only: the map is the simulation's own step
}

// Issue 11: every law is linearized the same way — continuous-time Jet Jacobians of plant + law
// with the law's loop states — and the sampled-data (ZOH) model is an option for every law.
// The hold delays by T/2: each phase margin of the sampled model is lower than the continuous
// one by ω_c T/2 at the gain crossover ω_c (plus second-order terms: 0.5° allowed).
TEST_CASE(
    "Backstepping and adaptive backstepping: continuous and sampled margins differ by the hold",
    "[linear][sampled]") {
  for (ControllerKind kind : {ControllerKind::kBackstepping, ControllerKind::kAdaptive}) {
    Mission m;
    m.controller.kind = kind;
    const QuadrotorPlant plant = QuadrotorPlant::nominal(kV);
    const NamedGains g = mission_gains(m);
    const LoopAnalysis c = analyze_mission(m, plant, g, HoverPoint{});
    AnalysisOptions so;
    so.sampled_data = true;
    const LoopAnalysis d = analyze_mission(m, plant, g, HoverPoint{}, so);
    const double T = m.simulation.dt_s * m.simulation.controller_period_steps;
    CHECK(c.closed_loop.sys.sample_time_s == 0.0);
    CHECK(d.closed_loop.sys.sample_time_s == T);
    CHECK(c.closed_loop.equilibrium_residual < 1e-8);
    CHECK(c.stable);
    CHECK(d.stable);
    // Plant states plus the law's continuous loop states (filters; and compensators).
    CHECK(c.closed_loop.sys.states() == (kind == ControllerKind::kBackstepping ? 20 : 28));
    for (size_t k = 0; k < c.loops.size(); ++k) {
      const LoopMargins& mc = c.loops[k].margins;
      const LoopMargins& md = d.loops[k].margins;
      REQUIRE(std::isfinite(mc.phase_margin_deg));
      const double lag_deg = mc.gain_crossover_rad_s * T / 2.0 * 180.0 / std::numbers::pi;
      INFO(law_name(kind, ScenarioKind::kQuadrotor)
           << " " << loop_name(c.loops[k].point) << ": continuous PM " << mc.phase_margin_deg
           << "° at " << mc.gain_crossover_rad_s << " rad/s, sampled " << md.phase_margin_deg
           << "°, hold lag " << lag_deg << "°");
      CHECK(md.gain_crossover_rad_s == Approx(mc.gain_crossover_rad_s).epsilon(2e-2));
      CHECK(std::abs(mc.phase_margin_deg - md.phase_margin_deg) <= lag_deg + 0.5);
      CHECK(mc.phase_margin_deg >= md.phase_margin_deg - 0.5);  // the hold only costs phase
    }
  }
}

// The continuous backstepping model against the nonlinear simulation: a small roll and climb
// perturbation decays as ẋ = A x predicts (first order), the law running every 1 ms.
TEST_CASE("The continuous backstepping model follows the nonlinear simulation", "[linear]") {
  Mission m;
  m.controller.kind = ControllerKind::kBackstepping;
  const QuadrotorPlant plant = QuadrotorPlant::nominal(kV);
  const NamedGains g = mission_gains(m);
  const ClosedLoopModel cl = continuous_closed_loop(m.controller, kV, plant, g, HoverPoint{}, {});
  REQUIRE(cl.sys.states() == 20);
  QuadReference ref;
  Backstepping c(kV, ref, g);
  const double T = 1e-3;
  QuadState<double> x = cl.trim.state;
  c.reset(0.0, x);
  x[idx::phi] += 0.02;
  x[idx::vz] += 0.1;
  Eigen::VectorXd dX = Eigen::VectorXd::Zero(20);
  dX[idx::phi] = 0.02;
  dX[idx::vz] = 0.1;
  // ẋ = A x by the exact matrix exponential over each ms.
  const Eigen::MatrixXd Phi = (cl.sys.A * T).exp();
  double worst = 0.0, peak = 0.0;
  for (int k = 0; k < 2000; ++k) {
    const QuadInput<double> u = c.update(k * T, x, T);
    x = rk4_step(plant, k * T, x, u, T);
    dX = Phi * dX;
    for (int i : {idx::phi, idx::p, idx::z, idx::vz, idx::y}) {
      worst = std::max(worst, std::abs(x[i] - cl.trim.state[i] - dX[i]));
      peak = std::max(peak, std::abs(dX[i]));
    }
  }
  INFO("worst difference " << worst << " against a peak of " << peak);
  CHECK(worst < 0.03 * peak);  // second-order terms and the 1 ms hold
}
