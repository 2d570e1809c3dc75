// The px4 law (control/laws/px4.hpp): its allocation scale, its margins on the x500, its gains'
// parameter file and their round trip.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "quadtune/control/laws/px4.hpp"
#include "quadtune/control/registry.hpp"
#include "quadtune/io/input_error.hpp"
#include "quadtune/io/params_file.hpp"
#include "quadtune/linear/loop_analysis.hpp"
#include "quadtune/model/vehicle_presets.hpp"
#include "quadtune/sim/mission.hpp"
#include "quadtune/tune/gain_problem.hpp"

#include "gentle_scenario.hpp"

using namespace quadtune;

namespace {

constexpr double kDeg = 180.0 / 3.14159265358979323846;

Mission px4_mission(const VehicleParams& v) {
  Mission m;
  m.vehicle = v;
  const bool known = parse_controller_name("px4", &m.controller.kind);
  REQUIRE(known);
  return m;
}

StateSpace loop_at(const Mission& m, LoopPoint p, bool sampled) {
  AnalysisOptions o;
  o.sampled_data = sampled;
  o.open_loop_models = false;
  o.multiloop = false;
  const LoopAnalysis a =
      analyze_mission(m, QuadrotorPlant::nominal(m.vehicle), mission_gains(m), HoverPoint{}, o);
  return a.loops[static_cast<int>(p)].loop_transfer;
}

}  // namespace

TEST_CASE("PX4's normalized torque and thrust on the x500 are its allocator's", "[px4]") {
  // PX4's pseudo-inverse allocation (control_allocator, ControlAllocationPseudoInverse)
  // normalizes the mix's roll and pitch columns by sqrt(|column|² / (rotors / 2)), yaw by its
  // largest entry, thrust by the mean |entry|. For four rotors at (±a, ±a), a = 0.174 m, each
  // of thrust T at full command (b ω_max² = 8.54858 N) and torque-to-thrust ratio km = 0.016 m,
  // the inverse's roll entries are ±1/(4 T a): normalized roll 1 gives the rotors ±1/√2 of full
  // thrust and a torque of 2√2 T a; yaw 1 gives 4 T km, thrust 1 gives 4 T.
  const VehicleParams v = *vehicle_preset("x500");
  const Px4Normalization n(v);
  const double T = 8.54858e-06 * 1000.0 * 1000.0, a = 0.174;
  CHECK(n.roll_torque_nm == Approx(2.0 * std::sqrt(2.0) * T * a).epsilon(1e-12));
  CHECK(n.pitch_torque_nm == Approx(2.0 * std::sqrt(2.0) * T * a).epsilon(1e-12));
  CHECK(n.yaw_torque_nm == Approx(4.0 * T * 0.016).epsilon(1e-12));
  CHECK(n.thrust_n == Approx(4.0 * T).epsilon(1e-12));
  // The hover thrust PX4's estimator converges to: m g over full thrust, 2 kg at 34.19 N.
  const NamedGains g = mission_gains(px4_mission(v));
  CHECK(g.get("MPC_THR_HOVER") == Approx(2.0 * kGravity / (4.0 * T)).epsilon(1e-12));
}

TEST_CASE("PX4's defaults on the x500: a stable loop, sampled margins the continuous ones",
          "[px4][linear]") {
  // As in sensing_test: the sampled model adds the zero-order hold (ωT/2) and reads each
  // first-order filter's current sample (a lead of ωT/2 per filter: the gyro low-pass, and the
  // law's own D-term and yaw-torque low-passes); the rest the two models share.
  const Mission m = px4_mission(*vehicle_preset("x500"));
  const double T = SimulationOptions{}.dt_s;
  // The six axis loops, then the cascade broken inside: at the rate and velocity set-points.
  const std::vector<LoopPoint> loops = law_loop_points(m.controller.kind);
  REQUIRE(loops.size() == 12);
  for (LoopPoint p : loops) {
    INFO("loop " << loop_name(p));
    const LoopMargins c = loop_margins(loop_at(m, p, false));
    const LoopMargins s = loop_margins(loop_at(m, p, true));
    CHECK(c.closed_loop_stable);
    CHECK(s.closed_loop_stable);
    CHECK(s.gain_crossover_rad_s == Approx(c.gain_crossover_rad_s).epsilon(0.05));
    CHECK(std::abs(s.phase_margin_deg - c.phase_margin_deg) <=
          c.gain_crossover_rad_s * T * 1.5 * kDeg + 0.5);
  }
  // Broken at a velocity set-point, the position loop is P/s behind a velocity loop that is
  // near unity well below its own bandwidth: it crosses over near its P gain (MPC_XY_P 0.95,
  // MPC_Z_P 1.0 rad/s; the velocity loops' lag moves it by less than 10 %).
  const NamedGains g = mission_gains(m);
  for (LoopPoint p : {LoopPoint::kVx, LoopPoint::kVz}) {
    const double kp = g.get(p == LoopPoint::kVz ? "MPC_Z_P" : "MPC_XY_P");
    CHECK(loop_margins(loop_at(m, p, false)).gain_crossover_rad_s == Approx(kp).epsilon(0.1));
  }
}

TEST_CASE("An exported .params file reads back to the same gains, inside PX4's ranges",
          "[px4][io]") {
  const Mission m = px4_mission(*vehicle_preset("x500"));
  NamedGains g = mission_gains(m);
  // Gains as a tuner leaves them: every free one moved off its default, to 17-digit values.
  std::vector<GainSpec> specs = g.specs();
  int k = 0;
  for (GainSpec& s : specs)
    if (s.lower < s.upper) s.value = s.lower + (s.upper - s.lower) * (0.1 + 0.037 * ++k) / 3.0;
  // One beyond PX4's range (a bound a user widened): exported at the range's end.
  for (GainSpec& s : specs)
    if (s.name == "MC_ROLLRATE_P") s.upper = 0.9, s.value = 0.8;
  g = NamedGains(specs);
  const std::string text = px4_params_text(g, "test");
  const std::vector<ParamLine> lines = parse_params_text(text, "t.params");
  REQUIRE(lines.size() == 20 + 3);  // the free gains and MC_*RATE_K
  for (const ParamLine& l : lines) {
    INFO(l.name);
    CHECK(l.type == 9);
    const auto r = px4_parameter_range(l.name);
    REQUIRE(r);
    CHECK(l.value >= r->min);
    CHECK(l.value <= r->max);
  }
  std::vector<std::string> ignored;
  const auto back = px4_gains_from_params(lines, g, "t.params", &ignored);
  CHECK(ignored.empty());
  REQUIRE(back.size() == 20);
  for (const auto& [name, value] : back) {
    INFO(name);
    CHECK(value == (name == "MC_ROLLRATE_P" ? 0.5 : g.get(name)));  // bit for bit
  }
  // Every default and every tuner bound of the law is inside PX4's documented range.
  const NamedGains defaults = Px4Multicopter::default_gains();
  for (const GainSpec& s : defaults.specs()) {
    INFO(s.name);
    const auto r = px4_parameter_range(s.name);
    REQUIRE(r);
    CHECK(s.lower >= r->min);
    CHECK(s.upper <= r->max);
  }
}

TEST_CASE("A vehicle's .params: the law's parameters taken, K folded in, the rest ignored",
          "[px4][io]") {
  const NamedGains g = Px4Multicopter::default_gains();
  const std::string text =
      "# Onboard parameters for Vehicle 1\n"
      "1\t1\tMC_ROLLRATE_P\t0.2\t9\r\n"
      "1\t1\tMC_ROLLRATE_K\t0.5\t9\n"
      "1\t1\tMPC_THR_HOVER\t0.6\t9\n"
      "1\t1\tSYS_AUTOSTART\t4001\t6\n"
      "1\t1\tCA_ROTOR0_PX\t0.13\t9\n";
  std::vector<std::string> ignored;
  const auto got =
      px4_gains_from_params(parse_params_text(text, "v.params"), g, "v.params", &ignored);
  CHECK(ignored == std::vector<std::string>{"SYS_AUTOSTART", "CA_ROTOR0_PX"});
  const auto value = [&](const std::string& n) {
    for (const auto& [name, v] : got)
      if (name == n) return v;
    return -1.0;
  };
  // output = K (P e + I ∫e + D ė) (mc_rate_control_params: MC_ROLLRATE_K): the parallel gains
  // are K P, K I, K D; the file's P and the default I and D (0.2, 0.003) each halved.
  CHECK(value("MC_ROLLRATE_P") == Approx(0.1));
  CHECK(value("MC_ROLLRATE_I") == Approx(0.1));
  CHECK(value("MC_ROLLRATE_D") == Approx(0.0015));
  CHECK(value("MPC_THR_HOVER") == 0.6);
  CHECK(value("MC_PITCHRATE_P") == -1.0);  // not in the file: the law's own stays
  CHECK_THROWS_AS(parse_params_text("1 1 A 1 9 extra\n", "x.params"), InputError);
}

TEST_CASE("px4's Jet gradient on the x500, through its sensing, equals central differences",
          "[px4][autodiff]") {
  // The generic check (tune_gain_test) flies the thesis vehicle, which senses nothing; here the
  // rates pass the x500's gyro filter and the law's own D-term filter, the estimates its hold,
  // the commands its delay, and the noise (a function of seed, plant and tick) is the same
  // in every evaluation.
  GainTuningOptions o;
  o.base = px4_mission(*vehicle_preset("x500"));
  o.scenarios = {{quadtune::testing::gentle(), 1.0}};
  GainProblem p(o);
  REQUIRE(p.exact_gradient());
  const int n = p.dimension();
  REQUIRE(n == 20);
  std::vector<double> z = p.start(), g(n);
  for (double& zj : z) zj = std::max(zj, 0.1);  // off the bounds (see tune_gain_test)
  p.cost(z.data(), g.data());
  int informative = 0;
  for (int j = 0; j < n; ++j) {
    const double h = 1e-6;
    std::vector<double> up = z, down = z;
    up[j] += h;
    down[j] -= h;
    const double fd = (p.evaluate(up.data()).cost - p.evaluate(down.data()).cost) / (2.0 * h);
    INFO(p.free_names()[j] << ": jet " << g[j] << ", difference " << fd);
    CHECK(g[j] == Approx(fd).epsilon(1e-4).margin(1e-9));
    informative += std::abs(fd) > 1e-8;
  }
  CHECK(informative >= 15);
}
