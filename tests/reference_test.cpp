// Reference signals, the pre-filter and step metrics against closed forms.
#include <algorithm>
#include <bit>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <vector>

#include "quadtune/metrics/step_metrics.hpp"
#include "quadtune/reference/prefilter.hpp"
#include "quadtune/reference/reference_cursor.hpp"
#include "quadtune/reference/scenario.hpp"

using namespace quadtune;

TEST_CASE("Sine and ramp derivatives equal central differences", "[reference]") {
  const Signal sine = Signal::sine(1.5, 0.25, 30.0, 2.0);
  const double h = 1e-5;
  for (double t : {0.0, 3.3, 17.1}) {
    CHECK(sine.at(t).rate ==
          Approx((sine.at(t + h).value - sine.at(t - h).value) / (2 * h)).epsilon(1e-8));
    CHECK(sine.at(t).accel ==
          Approx((sine.at(t + h).rate - sine.at(t - h).rate) / (2 * h)).epsilon(1e-7));
  }
  CHECK(Signal::ramp(1.0).at(12.5).value == 12.5);  // helix-climb zd = t
  for (const Signal& s : {sine, Signal::ramp(1.0, 2.0), Signal::pulse(1.0, 4.0),
                          Signal::piecewise({1.0}, {0.0, 3.0})})
    for (double t : {0.0, 0.7, 1.0, 2.5, 9.9}) CHECK(s.value(t) == s.at(t).value);
}

TEST_CASE("Pulse starts high and piecewise intervals are left-closed", "[reference]") {
  // SPEC §5: Simulink Pulse Generator, amplitude π/8, period 25 s, 50 % width, high at t = 0.
  const Signal pulse = Signal::pulse(M_PI / 8, 25.0);
  CHECK(pulse.at(0.0).value == Approx(M_PI / 8));
  CHECK(pulse.at(12.49).value == Approx(M_PI / 8));
  CHECK(pulse.at(12.5).value == 0.0);
  CHECK(pulse.at(25.0).value == Approx(M_PI / 8));
  const Scenario a = *builtin_scenario("aerodrome");
  CHECK(a.reference.x.at(4.999).value == 0.0);  // (3.13a): 0 on [0, 5)
  CHECK(a.reference.x.at(5.0).value == 5.0);
  CHECK(a.reference.x.at(20.0).value == -7.0);
  CHECK(a.reference.z.at(40.0).value == 0.0);
  // helix (3.12): xd = sin(0.25 t + 30), yd = cos(0.25 t + 30).
  const Scenario h = *builtin_scenario("helix");
  CHECK(h.reference.x.at(2.0).value == Approx(std::sin(30.5)));
  CHECK(h.reference.y.at(2.0).value == Approx(std::cos(30.5)).margin(1e-12));
}

TEST_CASE("Critically damped pre-filter reaches 90 % of a step at 3.89/wn", "[reference]") {
  // Step response of ωn²/(s + ωn)²: 1 − (1 + ωn t) e^{−ωn t}; it equals 0.9 at ωn t = 3.8897.
  ReferencePrefilter f(4.0);
  f.reset(0.0);
  const double dt = 1e-3;
  double t = 0.0;
  SignalSample s{};
  while (s.value < 0.9) {
    s = f.step(1.0, dt);
    t += dt;
  }
  CHECK(t == Approx(3.8897 / 4.0).margin(dt));
  // The derivative it reports equals the closed form ωn² t e^{−ωn t}.
  CHECK(s.rate == Approx(16.0 * t * std::exp(-4.0 * t)).epsilon(1e-9));
}

TEST_CASE("Step metrics of a first-order response match ln 9 tau and ln 50 tau", "[metrics]") {
  // y = 1 − e^{−t/τ}: rise 10–90 % = τ ln 9, 2 % settling = τ ln 50, no overshoot.
  const double tau = 0.8, dt = 1e-4;
  StepMetrics m;
  m.time_s = 0.0;
  m.from = 0.0;
  m.to = 1.0;
  m.segment_end_s = 10.0;
  for (double t = 0.0; t < 10.0; t += dt) m.add(t, 1.0 - std::exp(-t / tau), dt);
  CHECK(m.rise_time_s() == Approx(tau * std::log(9.0)).margin(2 * dt));
  CHECK(m.settling_time_s() == Approx(tau * std::log(50.0)).margin(2 * dt));
  CHECK(m.overshoot_pct == 0.0);
  CHECK(std::abs(m.steady_state_error) < 1e-5);
}

// The flight kernel's ReferenceCursor re-evaluates a signal only when its sample can change; its
// oracle is sample_references, which evaluates every signal at every call. Equal bit for bit on
// every built-in quadrotor scenario, over the mission grid, at each switching time and the double
// just below it, backwards in time, and at a NaN time.
TEST_CASE("ReferenceCursor gives sample_references' samples exactly, at any time in any order",
          "[reference]") {
  auto same = [](const SignalSample& a, const SignalSample& b) {
    auto eq = [](double u, double v) { return (std::isnan(u) && std::isnan(v)) || u == v; };
    return eq(a.value, b.value) && eq(a.rate, b.rate) && eq(a.accel, b.accel) &&
           std::signbit(a.value) == std::signbit(b.value);
  };
  int checked = 0;
  for (const std::string& name : builtin_scenario_names()) {
    const Scenario s = builtin_scenario(name).value();
    if (s.kind != ScenarioKind::kQuadrotor) continue;  // MRAC and rotor scenarios: no QuadReference
    const QuadReference& r = s.reference;
    std::vector<double> times;
    for (double t = 0.0; t <= s.duration_s; t += 1e-3) times.push_back(t);
    for (const Signal* sig : {&r.x, &r.y, &r.z, &r.psi, &r.phi, &r.theta})
      for (const StepEvent& e : sig->steps(s.duration_s))
        times.insert(times.end(), {std::nextafter(e.time_s, -1.0), e.time_s, e.time_s});
    const std::vector<double> forward = times;
    times.insert(times.end(), forward.rbegin(), forward.rend());  // and back again
    times.push_back(std::nan(""));
    times.push_back(2.0);
    ReferenceCursor cursor(r);
    for (const double t : times) {
      const QuadReferenceSample a = cursor.at(t), b = sample_references(r, t);
      INFO(name << " t = " << t);
      REQUIRE(same(a.x, b.x));
      REQUIRE(same(a.y, b.y));
      REQUIRE(same(a.z, b.z));
      REQUIRE(same(a.psi, b.psi));
      REQUIRE(same(a.phi, b.phi));
      REQUIRE(same(a.theta, b.theta));
      ++checked;
    }
  }
  CHECK(checked > 100000);
}

// The cursor holds a pulse between its edges (reference_cursor.hpp, pulse_hold). Oracle: the
// pulse's own formula (Signal::at) at every time, bit for bit, on a 1 ms grid of 40 periods and
// at the floating-point neighbours of every edge, whose computed position since/P's rounding
// decides; periods that are no binary fraction (0.1 s, 2.7 s), delays, and widths 0 and 1.
TEST_CASE(
    "ReferenceCursor holds a pulse between its edges and gives Signal::at's sample bit for bit",
    "[reference]") {
  struct Case {
    double amplitude, period_s, width, delay_s;
  };
  const Case cases[] = {{std::numbers::pi / 8, 25.0, 0.5, 0.0},
                        {1.0, 0.1, 0.3, 0.05},
                        {-2.0, 2.7, 0.999, 12.345},
                        {0.5, 1.0 / 3.0, 0.0, 0.0},
                        {0.7, 0.9, 1.0, 0.2},
                        {3.0, 1e-3, 0.5, 0.0}};
  long checked = 0;
  for (const Case& c : cases) {
    QuadReference r;
    r.psi = Signal::pulse(c.amplitude, c.period_s, c.width, c.delay_s);
    const double end = c.delay_s + 40.0 * c.period_s;
    std::vector<double> times;
    for (long k = 0; k * 1e-3 <= end; ++k) times.push_back(static_cast<double>(k) * 1e-3);
    for (long n = 0; n <= 40; ++n)
      for (const double edge :
           {c.delay_s + n * c.period_s, c.delay_s + (n + c.width) * c.period_s}) {
        double below = edge, above = edge;
        for (int i = 0; i < 8; ++i) {  // eight ulps either side, in time order
          below = std::nextafter(below, -1.0);
          above = std::nextafter(above, 1e300);
        }
        for (double t = below; t <= above; t = std::nextafter(t, 1e300)) times.push_back(t);
      }
    std::sort(times.begin(), times.end());
    ReferenceCursor cursor(r);
    for (const double t : times) {
      const double got = cursor.at(t).psi.value, want = r.psi.at(t).value;
      INFO("pulse period " << c.period_s << " delay " << c.delay_s << " t = " << t);
      REQUIRE(std::bit_cast<std::uint64_t>(got) == std::bit_cast<std::uint64_t>(want));
      ++checked;
    }
  }
  CHECK(checked > 150000);
}
