// Integrator accuracy against the adaptive oracle, and the thesis PID on the thesis scenarios.
#include <algorithm>
#include <array>
#include <bit>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "quadtune/control/attitude_command.hpp"
#include "quadtune/control/laws/cascade_pid.hpp"
#include "quadtune/control/registry.hpp"
#include "quadtune/model/trim.hpp"
#include "quadtune/sim/closed_loop.hpp"
#include "quadtune/sim/flight.hpp"
#include "quadtune/sim/mission.hpp"

using namespace quadtune;

namespace {

// Closed-loop helix for 3 s with the controller at 4 ms (held), integrated at step dt.
QuadState<double> helix_state(double dt, Integrator integrator) {
  Scenario s = *builtin_scenario("helix");
  s.duration_s = 3.0;
  const VehicleParams v = thesis_vehicle();
  const QuadrotorPlant plant = make_plant(v, s);
  CascadePid pid(v, s.reference, CascadePid::default_gains());
  SimulationOptions o;
  o.dt_s = dt;
  o.controller_period_steps = static_cast<int>(std::lround(4e-3 / dt));
  o.integrator = integrator;
  o.oracle_relative_tolerance = 1e-12;
  return simulate_quadrotor(plant, pid, s, o).final_state;
}

}  // namespace

TEST_CASE("RK4 error falls 16x when dt halves, against the Dormand-Prince oracle", "[sim]") {
  // Fourth order: e(dt) ≈ C dt⁴, so e(dt)/e(dt/2) ≈ 2⁴ = 16. The controller period is fixed at
  // 4 ms so both integrators see the same held inputs; the oracle runs at rtol 1e-12.
  const QuadState<double> oracle = helix_state(1e-3, Integrator::kDormandPrince);
  const double e1 = (helix_state(2e-3, Integrator::kRk4) - oracle).head<12>().norm();
  const double e2 = (helix_state(1e-3, Integrator::kRk4) - oracle).head<12>().norm();
  const double e3 = (helix_state(5e-4, Integrator::kRk4) - oracle).head<12>().norm();
  INFO("errors " << e1 << " " << e2 << " " << e3);
  CHECK(e1 / e2 == Approx(16.0).epsilon(0.15));
  CHECK(e2 / e3 == Approx(16.0).epsilon(0.15));
}

TEST_CASE("The thesis PID flies aerodrome and ends near the reference", "[sim][pid]") {
  Mission m;
  m.scenario = *builtin_scenario("aerodrome");
  const QuadrotorRun run = run_mission(m);
  REQUIRE_FALSE(run.status.failed);
  // Reference at 50 s: (−7, −7, 0). Table 3.3's x loop drifts in a slow growing oscillation
  // (SPEC §4.1), so the end point is about 2 m off in the plane; altitude is held tightly.
  CHECK(run.metrics.final_position_error_m < 2.5);
  CHECK(std::abs(run.final_state[idx::z]) < 0.05);
  CHECK(std::abs(run.final_state[idx::y] + 7.0) < 2.0);
  CHECK(run.metrics.max_tilt_rad < 35.0 * M_PI / 180.0);  // the tilt limit holds
  // Every piecewise step of x, y, z and the 4 yaw pulse edges is measured: 2 + 2 + 1 + 3 = 8.
  CHECK(run.metrics.steps.size() == 8);
}

namespace {

// SPEC §6's step metrics by their definition, from a step's samples (t, y, dt) in its segment:
// frac = (y − from) / (to − from) at every sample; the 10 % and 90 % times are frac's first
// crossings, the overshoot its largest excess over 1 [%], the settling time runs to the end of
// the last sample outside the 2 % band, unless the segment ends outside it.
struct StepByDefinition {
  double overshoot_pct = 0.0, rise_time_s = -1.0, settling_time_s = -1.0, steady_state_error = 0.0;
};
StepByDefinition step_by_definition(const StepMetrics& step,
                                    const std::vector<std::array<double, 3>>& samples) {
  StepByDefinition d;
  const double h = step.to - step.from, band = 0.02 * std::abs(h);
  double t10 = -1.0, t90 = -1.0, last_outside = 0.0;
  bool outside = true;
  for (const auto& [t, y, dt] : samples) {
    if (h == 0.0) break;
    const double frac = (y - step.from) / h;
    if (t10 < 0.0 && frac >= 0.1) t10 = t;
    if (t90 < 0.0 && frac >= 0.9) t90 = t;
    d.overshoot_pct = std::max(d.overshoot_pct, 100.0 * (frac - 1.0));
    outside = std::abs(y - step.to) > band;
    if (outside) last_outside = t + dt;
    d.steady_state_error = y - step.to;
  }
  d.rise_time_s = t10 >= 0.0 && t90 >= 0.0 ? t90 - t10 : -1.0;
  d.settling_time_s = outside ? -1.0 : last_outside - step.time_s;
  return d;
}

}  // namespace

TEST_CASE("A mission's step metrics equal their definition on every sample of the flight",
          "[sim][metrics]") {
  // The accumulator hands a sample only to the steps whose segment holds it (the set chosen again
  // at step times and segment ends only), one SIMD lane an axis (step_lanes.hpp), its branches
  // as selects; the oracle evaluates the definition on every sample of every step's segment.
  // Bit for bit: the same operations on the same samples. aerodrome: steps up and down on x, y, z
  // and yaw pulse edges (8 steps), with overshoot; adaptive-yaw: 15-20 m steps that saturate.
  int compared = 0;
  for (const char* name : {"aerodrome", "adaptive-yaw", "helix-climb"}) {
    const Scenario s = *builtin_scenario(name);
    const VehicleParams v = thesis_vehicle();
    const QuadrotorPlant plant = make_plant(v, s);
    CascadePid pid(v, s.reference, CascadePid::default_gains());
    MissionAccumulatorT<double> acc = mission_accumulator<double>(plant, s, true);
    QuadState<double> x;
    std::vector<std::pair<std::array<double, 2>, QuadState<double>>> flown;  // (t, dt), state
    const RunStatus st = fly(plant, pid, s, SimulationOptions{}, acc, x,
                             [&](double t, const QuadState<double>& state, const auto&, double dt) {
                               flown.push_back({{t, dt}, state});
                             });
    REQUIRE_FALSE(st.failed);
    const QuadrotorMetrics m = acc.metrics();
    for (const StepMetrics& step : m.steps) {
      const int row = step.axis == "psi" ? idx::psi : idx::x + (step.axis[0] - 'x');
      std::vector<std::array<double, 3>> samples;
      for (const auto& [time, state] : flown)
        if (time[0] >= step.time_s && time[0] < step.segment_end_s)
          samples.push_back({time[0], state[row], time[1]});
      const StepByDefinition d = step_by_definition(step, samples);
      INFO(name << " " << step.axis << " step at " << step.time_s << " s");
      CHECK(step.overshoot_pct == d.overshoot_pct);
      CHECK(step.rise_time_s() == d.rise_time_s);
      CHECK(step.settling_time_s() == d.settling_time_s);
      CHECK(step.steady_state_error == d.steady_state_error);
      ++compared;
    }
  }
  CHECK(compared >= 10);
}

TEST_CASE("The thesis PID flies helix and ends near the reference", "[sim][pid]") {
  Mission m;
  m.scenario = *builtin_scenario("helix");
  const QuadrotorRun run = run_mission(m);
  REQUIRE_FALSE(run.status.failed);
  // Reference at 50 s: (sin(42.5), cos(42.5), 25); the circle is tracked to within 0.3 m.
  CHECK(run.metrics.final_position_error_m < 0.3);
  CHECK(run.final_state[idx::z] == Approx(25.0).margin(0.05));
}

TEST_CASE("A diverging run is a failure with a time, never a NaN", "[sim]") {
  // Roll gain of the wrong sign: the vehicle flips; the run must stop with a finite failure time.
  Mission m;
  m.scenario = *builtin_scenario("aerodrome");
  m.gains = {{"U2.kp", 0.0}, {"U2.kd", 0.0}};
  m.scenario.initial.attitude = {0.3, 0.0, 0.0};
  m.scenario.initial.body_rates = {3.0, 0.0, 0.0};
  const QuadrotorRun run = run_mission(m);
  CHECK(run.status.failed);
  CHECK(run.status.failure == FailureKind::kAttitudeLimit);
  CHECK(run.status.failure_time_s > 0.0);
  CHECK(run.status.failure_time_s < 5.0);
  CHECK(std::isfinite(run.metrics.position.ise));
}

TEST_CASE("With ideal rotors the thesis PID flies aerodrome on the 12-state rigid body",
          "[sim][pid]") {
  // Ideal rotors: ω = ω_cmd at once (SPEC §2). Same mission without the 91 ms rotor lag. The
  // Table 3.3 x loop still drifts (final error 2.91 m measured, 2.02 m with rotor dynamics); the
  // altitude loop tracks a little better without the lag (z RMS 0.754 m against 0.790 m).
  Mission m;
  m.scenario = *builtin_scenario("aerodrome");
  m.controller.drive.ideal_rotors = true;
  const QuadrotorRun run = run_mission(m);
  REQUIRE_FALSE(run.status.failed);
  CHECK(run.metrics.final_position_error_m < 3.5);
  CHECK(std::abs(run.final_state[idx::z]) < 0.05);
  CHECK(run.metrics.axis[2].rms() < 0.79);
  CHECK_FALSE(run.metrics.inputs_are_voltages);
  // The rotor states follow the commands: at the end they hold the vehicle near hover speed.
  CHECK(run.final_state[idx::w1] == Approx(199.85).epsilon(0.05));
}

TEST_CASE("The plant clamps the motor voltage to [0, Vmax]", "[model]") {
  // Asking for 100 V gives the acceleration of 12 V (SPEC §2 voltage limits).
  const QuadrotorPlant plant = QuadrotorPlant::nominal(thesis_vehicle());
  QuadState<double> x = QuadState<double>::Zero();
  x.tail<4>().setConstant(200.0);
  const QuadState<double> a =
      plant.derivative(0.0, x, QuadInput<double>(QuadInput<double>::Constant(100.0)));
  const QuadState<double> b =
      plant.derivative(0.0, x, QuadInput<double>(QuadInput<double>::Constant(12.0)));
  CHECK(a[idx::w1] == b[idx::w1]);
  CHECK(b[idx::w1] == Approx(280.19 * 12.0 - 189.63 - 6.0612 * 200.0 - 0.0122 * 40000.0));
}

TEST_CASE(
    "Every quadrotor law commands the same when handed the plant's trigonometry and the "
    "kernel's references",
    "[sim]") {
  // The flight kernel (closed_loop.hpp, flight.hpp) computes sin and cos of φ, θ, ψ and samples
  // every reference once a step, and hands them to the law's update (and the trigonometry to
  // RK4's first stage, the references to the metrics). The plant's set carries ψ terms the
  // laws' own (φ and θ only) leaves at ψ = 0, so this also checks that no law reads them.
  // Exact equality: the same sines, cosines and samples, the same operations. Scenarios: steps
  // and a pulse (aerodrome, at and after x's step at 5 s), sines (helix), attitude mode
  // (adaptive-altitude).
  const VehicleParams v = thesis_vehicle();
  QuadState<double> x = QuadState<double>::Zero();
  x[idx::phi] = 0.21, x[idx::theta] = -0.14, x[idx::psi] = 0.7;
  x[idx::p] = 0.3, x[idx::q] = -0.2, x[idx::r] = 0.1, x[idx::vx] = 1.5, x[idx::vz] = -0.4;
  for (int i = 0; i < 4; ++i) x[idx::w1 + i] = 400.0 + 10.0 * i;
  for (const char* name : {"aerodrome", "helix", "adaptive-altitude"}) {
    const Scenario s = *builtin_scenario(name);
    for (const LawEntry* law : quadrotor_laws()) {
      const ControllerKind kind = law->controller;
      ControllerConfig c;
      c.kind = kind;
      const NamedGains g = law->default_gains();
      with_quadrotor_law(c, v, s.reference, g, [&](auto& own) {
        with_quadrotor_law(c, v, s.reference, g, [&](auto& shared) {
          own.reset(0.0, x);
          shared.reset(0.0, x);
          for (double t : {0.0, 1e-3, 2e-3, 5.0, 5.001}) {
            const QuadInput<double> a = own.update(t, x, 1e-3);
            const QuadInput<double> b = shared.update(t, x, 1e-3, QuadrotorPlant::attitude_trig(x),
                                                      sample_references(s.reference, t));
            INFO(name << ", " << controller_name(kind) << ", t = " << t);
            for (int i = 0; i < 4; ++i) CHECK(a[i] == b[i]);
          }
        });
      });
    }
  }
}

TEST_CASE("The heading's cached sine and cosine are std::sin and std::cos of the latest heading",
          "[sim]") {
  // HeadingTrig (attitude_command.hpp) recomputes only when ψd's bits change. Oracle: std::sin
  // and std::cos of each heading, bit for bit — through repeats, −0 after +0 (sin −0 is −0),
  // and NaN (which never matches itself, so it recomputes and stays NaN).
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double headings[] = {0.0, 0.0, 0.3927, 0.3927, -0.0, -0.0, 1.0, nan, nan, -2.5, 0.0};
  HeadingTrig h;
  auto bits = [](double v) { return std::bit_cast<std::uint64_t>(v); };
  for (double psi : headings) {
    h.at(psi);
    INFO("psi " << psi << (std::signbit(psi) ? " (negative sign)" : ""));
    CHECK(bits(h.sin()) == bits(std::sin(psi)));
    CHECK(bits(h.cos()) == bits(std::cos(psi)));
  }
}

// The kernel's non-finite test for a double state (finite_state.hpp, sums of x_i * 0 compared
// with themselves) against Eigen's allFinite, element by element: ±inf, NaN, the largest doubles
// (whose sum would overflow, not their products with 0), subnormals and −0, at every position.
TEST_CASE("The kernel's finite-state test agrees with allFinite on every special value", "[sim]") {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const double specials[] = {kInf,
                             -kInf,
                             std::nan(""),
                             std::numeric_limits<double>::max(),
                             -std::numeric_limits<double>::max(),
                             std::numeric_limits<double>::denorm_min(),
                             -0.0,
                             1.0};
  for (const double v : specials)
    for (int i = 0; i < kStateSize; ++i) {
      QuadState<double> x = QuadState<double>::Constant(std::numeric_limits<double>::max());
      x[i] = v;
      INFO("x[" << i << "] = " << v);
      CHECK(all_finite(x) == x.allFinite());
      CHECK(all_finite(x) == std::isfinite(v));
    }
  CHECK(all_finite(QuadState<double>::Zero()));
}

// RK4 tests the state it has just formed, before writing it (rk4.hpp): its answer is Eigen's
// allFinite of the state it wrote, from hover with each row in turn set to a special value (the
// largest doubles overflow in the derivative; a subnormal or −0 stays finite).
TEST_CASE("RK4's finite-state answer is allFinite of the state it writes", "[sim]") {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const QuadrotorPlant plant = QuadrotorPlant::nominal(thesis_vehicle());
  const HoverTrim trim = hover_trim(plant.params);
  const QuadState<double> hover = trim.state;
  const QuadInput<double> u = QuadInput<double>::Constant(trim.voltage);
  const double specials[] = {kInf,
                             -kInf,
                             std::nan(""),
                             std::numeric_limits<double>::max(),
                             std::numeric_limits<double>::denorm_min(),
                             -0.0};
  int non_finite = 0;
  for (const double v : specials)
    for (int i = 0; i < kStateSize; ++i) {
      QuadState<double> x = hover;
      x[i] = v;
      INFO("x[" << i << "] = " << v);
      const bool finite = rk4_advance(plant, 0.0, x, u, 1e-3, plant.attitude_trig(x));
      CHECK(finite == x.allFinite());
      non_finite += !finite;
    }
  CHECK(non_finite >= 3 * kStateSize);  // every ±inf and NaN at least
  QuadState<double> x = hover;
  CHECK(rk4_advance(plant, 0.0, x, u, 1e-3, plant.attitude_trig(x)));
}

// A flight whose state turns non-finite fails at the step that made it so (closed_loop.hpp):
// a law that commands NaN voltages from t = 0.25 s on makes the state after that step NaN, so
// the run ends after step 251 at t = 0.251 s with kNonFinite.
TEST_CASE("A closed loop whose state turns non-finite fails at that step", "[sim]") {
  const QuadrotorPlant plant = QuadrotorPlant::nominal(thesis_vehicle());
  const HoverTrim trim = hover_trim(plant.params);
  struct NanAfter {
    double vh;
    QuadInput<double> update(double t, const QuadState<double>&, double) const {
      return QuadInput<double>::Constant(t < 0.25 - 1e-12 ? vh : std::nan(""));
    }
  } law{trim.voltage};
  long samples = 0;
  auto observe = [&](double, const QuadState<double>& s, const QuadInput<double>&, double) {
    CHECK(s.allFinite());  // the observer never sees the non-finite state
    ++samples;
    return FailureKind::kNone;
  };
  QuadState<double> x = trim.state;
  const RunStatus status = run_closed_loop(plant, law, x, 1.0, SimulationOptions{}, observe);
  CHECK(status.failed);
  CHECK(status.failure == FailureKind::kNonFinite);
  CHECK(status.steps == 251);
  CHECK(status.failure_time_s == Approx(0.251).epsilon(1e-12));
  CHECK(samples == 251);
}
