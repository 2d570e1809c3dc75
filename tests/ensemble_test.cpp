// Ensembles in SIMD lanes: every lane of an ensemble flight equals the scalar flight
// of its plant. The oracle is the scalar kernel itself (sim/flight.hpp), flown plant by plant;
// the lanes do the same IEEE operations, so the 1e-9 relative bound has a wide margin.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <iomanip>
#include <limits>
#include <vector>

#include "gentle_scenario.hpp"
#include "quadtune/control/registry.hpp"
#include "quadtune/sim/ensemble_flight.hpp"
#include "quadtune/sim/flight.hpp"
#include "quadtune/sim/mission.hpp"
#include "quadtune/simd/lane_math.hpp"
#include "quadtune/tune/comparison.hpp"
#include "quadtune/tune/gain_problem.hpp"

using namespace quadtune;

namespace {

// |a − b| <= rel max(|a|, |b|) (or both below 1e-300).
bool close(double a, double b, double rel = 1e-9) {
  return std::abs(a - b) <= rel * std::max({std::abs(a), std::abs(b), 1e-300});
}

// kLaneWidth plants around the scenario's plant: heavier, asymmetric inertia, more drag, a weak
// motor; the last lane's rotor 1 is at 30 %, so it rolls over and fails (attitude limit). (At
// 40 % adaptive backstepping held the four-lane build's last plant through the 12 s of
// aerodrome.)
std::vector<QuadrotorPlant> sampled_plants(const Scenario& s) {
  std::vector<QuadrotorPlant> plants;
  for (int i = 0; i < kLaneWidth; ++i) {
    QuadrotorPlant p = make_plant(thesis_vehicle(), s);
    const double scale = 1.0 + 0.05 * i;  // the scenario's own mass profile, or the thesis's
    if (s.plant.mass) {                   // make_plant took it
      p.mass.initial_kg *= scale;
      p.mass.final_kg *= scale;
    } else {
      p.mass = MassProfile::constant(0.486 * scale);
    }
    p.params.Ix *= 1.0 + 0.1 * (i % 3);
    p.params.Kfdx *= 1.0 + 2.0 * (i % 2);
    p.motor_efficiency[i % 4] = 1.0 - 0.03 * i;
    if (i == kLaneWidth - 1) p.motor_efficiency[0] = 0.3;
    plants.push_back(p);
  }
  return plants;
}

// The law's parameter estimates at the end of a flight (of one lane for an ensemble); none for
// a law that does not adapt.
template <typename Law>
std::vector<double> final_estimates(const Law& law, int lane) {
  if constexpr (requires { law.estimate_values(lane); }) {
    const auto e = law.estimate_values(lane);
    return {e.begin(), e.end()};
  }
  return {};
}

// How closely a lane must follow its scalar flight.
struct LaneTolerance {
  double metric_rel = 1e-9;  // status, metrics, cost terms: the bound
  double final_rel = 1e-9;   // final state, final position error and estimates, relative
  double final_abs = 1e-12;  // or absolute (SI units: a state at rest is rounding noise)
  // Skip a plant whose scalar flight is chaotic: its ITAE moves by more than 1e-9 relative when
  // the mass changes by 1e-15 relative (the flight keeps fewer digits than any bound tests).
  bool skip_chaotic = false;
};

// Flies the sampled plants in one ensemble and each alone with the law of `kind`, and checks
// every lane against its scalar flight: status, metrics, cost terms, the final state and, for
// adaptive backstepping, the final estimates.
void check_lanes(ControllerKind kind, const char* scenario = "aerodrome", double duration_s = 12.0,
                 LaneTolerance tol = {}) {
  Scenario s = *builtin_scenario(scenario);
  s.duration_s = duration_s;  // aerodrome: the first x and y steps and a yaw pulse
  const std::vector<QuadrotorPlant> plants = sampled_plants(s);
  const SimulationOptions opt;
  ControllerConfig c;
  c.kind = kind;
  const NamedGains gains = default_gains(kind);
  std::vector<std::vector<double>> lane_estimates(kLaneWidth);
  const EnsembleFlight f =
      with_ensemble_law(c, thesis_vehicle(), s.reference, gains, [&](auto& law) {
        EnsembleFlight flight = fly_ensemble(plants, law, s, opt);
        for (int i = 0; i < kLaneWidth; ++i) lane_estimates[i] = final_estimates(law, i);
        return flight;
      });
  const CostTerms<EnsembleScalar> lane_sums = f.acc.terms();
  int failures = 0, checked = 0;
  auto agree = [&](double a, double b) { return close(a, b, tol.metric_rel); };
  auto near = [&](double a, double b) {
    return close(a, b, tol.final_rel) || std::abs(a - b) <= tol.final_abs;
  };
  for (int i = 0; i < kLaneWidth; ++i) {
    INFO("lane " << i);
    // The scalar flight of plant p; its ITAE.
    auto fly_alone = [&](const QuadrotorPlant& p, MissionAccumulatorT<double>& acc,
                         QuadState<double>& x, std::vector<double>& estimates) {
      return with_quadrotor_law(c, thesis_vehicle(), s.reference, gains, [&](auto& law) {
        const RunStatus r =
            fly(p, law, s, opt, acc, x, [](double, const auto&, const auto&, double) {});
        estimates = final_estimates(law, 0);
        return r;
      });
    };
    MissionAccumulatorT<double> acc = mission_accumulator<double>(plants[i], s, false);
    QuadState<double> x;
    std::vector<double> estimates;
    const RunStatus st = fly_alone(plants[i], acc, x, estimates);
    failures += st.failed;
    if (tol.skip_chaotic) {
      QuadrotorPlant nudged = plants[i];
      nudged.mass.initial_kg *= 1.0 + 1e-15;
      nudged.mass.final_kg *= 1.0 + 1e-15;
      MissionAccumulatorT<double> acc2 = mission_accumulator<double>(nudged, s, false);
      QuadState<double> x2;
      std::vector<double> e2;
      fly_alone(nudged, acc2, x2, e2);
      if (!close(acc.metrics().position.itae, acc2.metrics().position.itae, 1e-9)) continue;
    }
    ++checked;
    CHECK(f.status[i].failed == st.failed);
    CHECK(f.status[i].failure == st.failure);
    CHECK(f.status[i].steps == st.steps);
    CHECK(agree(f.status[i].failure_time_s, st.failure_time_s));
    const QuadrotorMetrics a = f.acc.metrics(i), b = acc.metrics();
    CHECK(agree(a.position.ise, b.position.ise));
    CHECK(agree(a.position.iae, b.position.iae));
    CHECK(agree(a.position.itae, b.position.itae));
    CHECK(agree(a.position.max_abs, b.position.max_abs));
    CHECK(agree(a.yaw.ise, b.yaw.ise));
    CHECK(agree(a.yaw.itae, b.yaw.itae));
    CHECK(agree(a.yaw.max_abs, b.yaw.max_abs));
    CHECK(agree(a.effort_voltage, b.effort_voltage));
    CHECK(agree(a.saturated_time_s, b.saturated_time_s));
    CHECK(agree(a.max_tilt_rad, b.max_tilt_rad));
    CHECK(near(a.final_position_error_m, b.final_position_error_m));
    CHECK(agree(a.duration_s, b.duration_s));
    const CostTerms<double> ta = lane_terms(lane_sums, i), tb = acc.terms();
    CHECK(agree(ta.position_itae, tb.position_itae));
    CHECK(agree(ta.yaw_iae, tb.yaw_iae));
    CHECK(agree(ta.effort, tb.effort));
    CHECK(agree(ta.saturation, tb.saturation));
    CHECK(agree(ta.max_tilt_deg, tb.max_tilt_deg));
    if (!st.failed) {
      for (int j = 0; j < kStateSize; ++j) {
        INFO("state " << j << ": " << std::setprecision(17) << f.final_state[j][i] << " vs "
                      << x[j]);
        CHECK(near(f.final_state[j][i], x[j]));
      }
      REQUIRE(lane_estimates[i].size() == estimates.size());
      for (size_t j = 0; j < estimates.size(); ++j) {
        INFO("estimate " << j << ": " << std::setprecision(17) << lane_estimates[i][j] << " vs "
                         << estimates[j]);
        CHECK(near(lane_estimates[i][j], estimates[j]));
      }
    }
  }
  // The weak-rotor lane fails and the others fly on: both cases are exercised.
  CHECK(failures == 1);
  CHECK(f.status[kLaneWidth - 1].failed);
  CHECK(checked >= kLaneWidth / 2);  // most plants are not chaotic
}

}  // namespace

TEST_CASE("Every lane of an ensemble flight of a law without adaptation equals its plant's",
          "[ensemble]") {
  for (const LawEntry* law : quadrotor_laws())
    if (law->adaptation_gains.empty()) {
      INFO(law->name);
      check_lanes(law->controller);
    }
}

TEST_CASE("Every lane of an ensemble adaptive backstepping flight equals the scalar flight",
          "[ensemble]") {
  // The adaptation pauses beyond 20° of roll or pitch lane by lane: the weak-rotor lane tilts
  // past it before it fails while the others adapt on. adaptive-yaw (asymmetric inertia, yaw
  // friction) and adaptive-altitude (the mass falls in flight) move the estimates.
  //
  // An adaptive flight is ill-conditioned: its adaptation pause and projections switch, and a
  // last-bit difference can move a switching instant. Measured (scalar against scalar, plant
  // mass changed by 1e-15 relative): the final state moves by up to 1e-9 relative on aerodrome
  // and 7.4e-8 on adaptive-altitude, whose plants 2, 4 and 6 of the eight-lane build are
  // chaotic (ITAE moves by 1.5e-5, 1.7e-6 and 1.3e-2) and are skipped. libmvec's last bits and
  // FMA move a switching instant on aerodrome's first plant in the eight-lane build: ITAE
  // 41.96403 in a lane against 41.96397 alone (1.4e-6; eight lanes of that one plant agree
  // with each other bit for bit, so it is the arithmetic, not the lanes mixing), and there its
  // final y is 6.81 against 6.84 µm and the yaw-friction estimate 3.4062e-5 against 3.4053e-5.
  // Hence 1e-5 for the metrics, and 1e-3 relative or 1e-6 absolute at the end of the flight.
  const LaneTolerance adaptive{1e-5, 1e-3, 1e-6, true};
  SECTION("aerodrome") {
    check_lanes(ControllerKind::kAdaptive, "aerodrome", 12.0, adaptive);
  }
  SECTION("adaptive-yaw") {
    check_lanes(ControllerKind::kAdaptive, "adaptive-yaw", 15.0, adaptive);
  }
  SECTION("adaptive-altitude") {
    check_lanes(ControllerKind::kAdaptive, "adaptive-altitude", 20.0, adaptive);
  }
}

TEST_CASE("A batch comparison flown in lanes reports what each plant's own mission gives",
          "[ensemble]") {
  // 1 + 4 sampled plants in groups of kLaneWidth (a group of one flies alone); the oracle is
  // run_mission, the path quadtune-sim takes, on the same perturbed scenario.
  ComparisonOptions o;
  o.scenarios = {*builtin_scenario("aerodrome")};
  o.scenarios[0].duration_s = 10.0;
  o.entries = {{"pid", ControllerKind::kPid, {}, "defaults"}};
  o.robust.samples = 4;
  o.robust.seed = 7;
  o.keep_runs = true;
  const ComparisonResult r = run_comparison(o, nullptr, nullptr);
  REQUIRE(r.runs.size() == 5);
  for (size_t p = 0; p < r.runs.size(); ++p) {
    INFO("plant " << p);
    Mission m = o.base;
    m.controller.kind = ControllerKind::kPid;
    m.scenario = perturbed(o.scenarios[0], r.plants[p]);
    const QuadrotorRun one = run_mission(m);
    const ComparisonRun& c = r.runs[p];
    CHECK(c.plant == p);
    CHECK(c.failed == one.status.failed);
    CHECK(close(c.itae, one.metrics.position.itae));
    CHECK(close(c.position_rms_m, one.metrics.position.rms()));
    CHECK(close(c.yaw_rms_rad, one.metrics.yaw.rms()));
    CHECK(close(c.effort_voltage, one.metrics.effort_voltage));
    CHECK(close(c.max_tilt_deg, one.metrics.max_tilt_rad * 180.0 / M_PI));
    CHECK(close(c.final_position_error_m, one.metrics.final_position_error_m));
  }
}

TEST_CASE("Lane arithmetic is double arithmetic lane by lane", "[ensemble]") {
  // The same expressions in double, one lane at a time (including a NaN lane for isfinite and
  // the select that keeps it out). Equal to 1e-14 relative, not bit for bit: with FMA
  // (-march=native) the compiler may contract a scalar a*b+c and the lane one differently.
  EnsembleScalar a, b;
  for (int i = 0; i < kLaneWidth; ++i) {
    a.set(i, 0.3 + 1.7 * i);
    b.set(i, i == 1 ? std::nan("") : -2.1 + 0.9 * i);
  }
  const EnsembleScalar r = sqrt(a) * b / (a + 1.0) - abs_value(b);
  const EnsembleScalar w = wrap_angle(EnsembleScalar(a * 7.0));
  const MaskOf<EnsembleScalar> finite = isfinite(r);
  const EnsembleScalar kept = select(finite, r, EnsembleScalar(0.0));
  for (int i = 0; i < kLaneWidth; ++i) {
    const double ai = 0.3 + 1.7 * i, bi = i == 1 ? std::nan("") : -2.1 + 0.9 * i;
    const double ri = std::sqrt(ai) * bi / (ai + 1.0) - std::abs(bi);
    CHECK(finite[i] == std::isfinite(ri));
    CHECK(kept[i] == Approx(std::isfinite(ri) ? ri : 0.0).epsilon(1e-14));
    CHECK(w[i] == Approx(wrap_angle(ai * 7.0)).margin(1e-13));  // fmod of an angle near 15 rad
  }
}

TEST_CASE("Lane sines and cosines are libm's to 4 ulp, at once or apart", "[ensemble]") {
  // sin_cos of lanes is one libmvec sincos call (with libmvec), sin and cos two others: each
  // within 4 ulp of libm's (the glibc manual's bound for libmvec), and a NaN or an infinity
  // gives NaN as libm does (checked as 4 ε relative, at most twice 4 ulp). Arguments from 1e-300
  // to 1e5 rad, ±0 and both signs.
  const double nan = std::nan(""), inf = std::numeric_limits<double>::infinity();
  const std::vector<double> v = {0.0, -0.0, 1e-300, 1e-8,  0.3, -0.7, 1.5707963267948966,
                                 3.0, -3.2, 10.0,   -42.5, 1e3, 1e5,  nan,
                                 inf, -inf};
  auto within_4ulp = [](double a, double b) {
    if (std::isnan(b)) return std::isnan(a);
    return std::abs(a - b) <= 4.0 * std::numeric_limits<double>::epsilon() * std::abs(b);
  };
  for (size_t first = 0; first < v.size(); first += kLaneWidth) {
    EnsembleScalar x;
    for (int i = 0; i < kLaneWidth; ++i) x.set(i, v[(first + i) % v.size()]);
    EnsembleScalar s, c;
    sin_cos(x, s, c);
    const EnsembleScalar s_apart = sin(x), c_apart = cos(x);
    for (int i = 0; i < kLaneWidth; ++i) {
      INFO("x = " << x[i]);
      CHECK(within_4ulp(s[i], std::sin(x[i])));
      CHECK(within_4ulp(c[i], std::cos(x[i])));
      CHECK(within_4ulp(s_apart[i], std::sin(x[i])));
      CHECK(within_4ulp(c_apart[i], std::cos(x[i])));
    }
  }
}

TEST_CASE("The helpers of a double and of lanes keep the branches' values at NaN, ±0 and ±inf",
          "[ensemble]") {
  // abs_value, clamp_value, max and min are single instructions for a double and for lanes
  // (ANDPD, MAXPD/MINPD); the oracle is their definitions as branches (std::max, std::min, and
  // "x < lo ? lo : x > hi ? hi : x"), value for value, a NaN staying NaN. The one difference
  // allowed is the sign of a zero from abs_value (−0 gives +0, which == compares equal).
  const double nan = std::nan(""), inf = std::numeric_limits<double>::infinity();
  const std::vector<double> v = {nan, -inf, -2.0, -0.0, 0.0, 0.5, 2.0, inf};
  auto same = [](double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; };
  for (double x : v) {
    INFO("x = " << x);
    CHECK(same(abs_value(x), x < 0.0 ? -x : x));
    CHECK_FALSE(std::signbit(abs_value(x)));
    const double branch_clamp = x < -1.0 ? -1.0 : (x > 1.0 ? 1.0 : x);
    CHECK(same(clamp_value(x, -1.0, 1.0), branch_clamp));
    const EnsembleScalar lx(x);
    for (int i = 0; i < kLaneWidth; ++i) {
      CHECK(same(abs_value(lx)[i], abs_value(x)));
      CHECK(std::signbit(abs_value(lx)[i]) == std::signbit(abs_value(x)));
      CHECK(same(clamp_value(lx, -1.0, 1.0)[i], branch_clamp));
    }
    for (double y : v) {
      INFO("y = " << y);
      const EnsembleScalar ly(y);
      for (int i = 0; i < kLaneWidth; ++i) {
        CHECK(same(max(lx, ly)[i], std::max(x, y)));
        CHECK(same(min(lx, ly)[i], std::min(x, y)));
        CHECK(std::signbit(max(lx, ly)[i]) == std::signbit(std::max(x, y)));
        CHECK(std::signbit(min(lx, ly)[i]) == std::signbit(std::min(x, y)));
      }
    }
  }
}

TEST_CASE("A robust evaluation flown in lanes gives each plant's own cost terms", "[ensemble]") {
  // 1 + 5 plants: the double evaluation flies them in groups of kLaneWidth; the oracle is each
  // plant's own scalar mission (run_mission) on the same perturbed scenario. The scenario does
  // not saturate the rotors: in saturation the voltage clamps and the allocation switch, and a
  // last-bit difference (libmvec, FMA contraction) can move a switching instant by a step
  // (README, Known limitations).
  GainTuningOptions o;
  o.scenarios = {{testing::gentle(), 1.0}};
  o.robust.samples = 5;
  o.robust.seed = 3;
  GainProblem p(o);
  const GainEvaluation e = p.evaluate(p.start().data());
  REQUIRE(e.cases.size() == 6);
  for (size_t c = 0; c < e.cases.size(); ++c) {
    INFO("plant " << c);
    Mission m = o.base;
    m.scenario = perturbed(o.scenarios[0].scenario, p.plants()[c]);
    const QuadrotorRun one = run_mission(m);
    const CostTerms<double> t = cost_terms(one.metrics);
    const CaseResult& r = e.cases[c];
    CHECK(r.failed == one.status.failed);
    CHECK(close(r.terms.position_itae, t.position_itae));
    CHECK(close(r.terms.position_ise, t.position_ise));
    CHECK(close(r.terms.yaw_iae, t.yaw_iae));
    CHECK(close(r.terms.effort, t.effort));
    CHECK(close(r.terms.max_tilt_deg, t.max_tilt_deg));
    CHECK(r.terms.saturation == t.saturation);
    CHECK(close(r.final_position_error_m, one.metrics.final_position_error_m));
  }
}
