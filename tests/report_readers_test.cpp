// Issue 11: every report the tools write is read back by its reader in io (report_readers.hpp),
// which quadtune-report draws from. Each writer is round-tripped through text (dump, parse) and
// its reader, and the values read are checked against the library objects they came from — so
// a key renamed on one side, or a path spelled differently, fails here.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>

#include "gentle_scenario.hpp"
#include "quadtune/control/registry.hpp"
#include "quadtune/io/comparison_report.hpp"
#include "quadtune/io/linearize_report.hpp"
#include "quadtune/io/report_readers.hpp"
#include "quadtune/io/sim_report.hpp"
#include "quadtune/io/tune_report.hpp"
#include "quadtune/linear/loop_analysis.hpp"
#include "quadtune/tune/comparison.hpp"

using namespace quadtune;

namespace {

// Through text, as a file would carry it.
nlohmann::ordered_json through_text(const nlohmann::ordered_json& j) {
  return nlohmann::ordered_json::parse(j.dump(2));
}

}  // namespace

TEST_CASE("The sim report reads back as the run's metrics and estimates", "[io][report]") {
  Mission m;
  m.controller.kind = ControllerKind::kAdaptive;
  m.scenario = builtin_scenario("adaptive-yaw").value();
  m.scenario.duration_s = 5.0;
  const QuadrotorRun run = run_mission(m);
  const SimReportView v = read_sim_report(through_text(sim_report(m, run)), "sim.json");
  CHECK(v.law == "adaptive-backstepping");
  CHECK(v.scenario == "adaptive-yaw");
  CHECK(v.flight.failed == run.status.failed);
  CHECK(std::isnan(v.flight.failure_time_s));  // flew to the end: null
  const FlightMetricsView& f = v.flight.metrics;
  REQUIRE(f.quadrotor);
  CHECK(f.position_itae == run.metrics.position.itae);  // exact: JSON keeps 17 digits
  CHECK(f.position_rms_m == run.metrics.position.rms());
  CHECK(f.final_position_error_m == run.metrics.final_position_error_m);
  CHECK(f.yaw_rms_rad == run.metrics.yaw.rms());
  CHECK(f.max_tilt_deg == Approx(run.metrics.max_tilt_rad * 180.0 / M_PI).epsilon(1e-15));
  CHECK(f.saturation_fraction == run.metrics.saturation_fraction());
  REQUIRE(v.estimates.size() == run.estimates.size());
  for (size_t k = 0; k < v.estimates.size(); ++k) {
    CHECK(v.estimates[k].name == run.estimates[k].name);
    CHECK(v.estimates[k].final_value == run.estimates[k].final_value);
    CHECK(v.estimates[k].true_value == run.estimates[k].true_value);
  }
  // A single-state example: the tracking form.
  Mission t;
  t.controller.kind = ControllerKind::kAdaptive;
  t.scenario = builtin_scenario("mrac-sine").value();
  const TrackingRun tr = run_tracking_mission(t);
  const SimReportView tv = read_sim_report(through_text(sim_report(t, tr)), "mrac.json");
  CHECK_FALSE(tv.flight.metrics.quadrotor);
  CHECK(tv.flight.metrics.tracking_rms == tr.metrics.error.rms());
  CHECK(tv.flight.metrics.final_tracking_error == tr.metrics.final_error);
}

TEST_CASE("The linearize report reads back as the analysis, loop transfers included",
          "[io][report][linear]") {
  for (const LawEntry* law : quadrotor_laws()) {
    const ControllerKind kind = law->controller;
    Mission m;
    m.controller.kind = kind;
    const NamedGains g = mission_gains(m);
    const LoopAnalysis a = analyze_mission(m, QuadrotorPlant::nominal(m.vehicle), g, HoverPoint{});
    const LinearizeReportView v =
        read_linearize_report(through_text(linearize_report(m, g, HoverPoint{}, a)), "l.json");
    CHECK(v.law == law_name(kind, ScenarioKind::kQuadrotor));
    CHECK(v.stable == a.stable);
    REQUIRE(v.eigenvalues.size() == a.eigenvalues.size());
    for (size_t k = 0; k < a.eigenvalues.size(); ++k) CHECK(v.eigenvalues[k] == a.eigenvalues[k]);
    REQUIRE(v.loops.size() == a.loops.size());
    for (size_t k = 0; k < a.loops.size(); ++k) {
      const LoopMargins& mm = a.loops[k].margins;
      const LinearizeReportView::Loop& l = v.loops[k];
      CHECK(l.margins.name == loop_name(a.loops[k].point));
      CHECK(l.margins.break_at == break_point_name(a.loops[k].point));
      CHECK(l.margins.phase_margin_deg == mm.phase_margin_deg);
      CHECK(l.margins.gain_crossover_rad_s == mm.gain_crossover_rad_s);
      // Infinite margins are written as null and read as NaN.
      CHECK((std::isfinite(mm.gain_margin_db) ? l.margins.gain_margin_db == mm.gain_margin_db
                                              : std::isnan(l.margins.gain_margin_db)));
      const StateSpace& L = a.loops[k].loop_transfer;
      CHECK(l.loop_transfer.A == L.A);
      CHECK(l.loop_transfer.B == L.B);
      CHECK(l.loop_transfer.C == L.C);
      CHECK(l.loop_transfer.D == L.D);
      CHECK(l.loop_transfer.sample_time_s == L.sample_time_s);
      // And the margins recomputed from what was read are the ones reported.
      CHECK(loop_margins(l.loop_transfer).phase_margin_deg == Approx(mm.phase_margin_deg));
    }
  }
}

TEST_CASE("The tune report reads back as the outcome it was written from", "[io][report][tune]") {
  GainTuningOptions o;
  o.scenarios = {{quadtune::testing::gentle(), 1.0}};
  o.free = {"x.kp", "x.kd", "U3.kd"};
  o.constraints = {{"max_tilt_deg", 30.0, true}};
  GainProblem p(o);
  TuneOutcome out;
  out.problem = &p;
  out.optimizer.algorithm = "LN_COBYLA";
  out.optimizer.max_evaluations = 12;
  out.result = optimize(p, out.optimizer, RunControl{});
  const std::vector<double> z0 = p.start();
  out.initial = p.evaluate(z0.data());
  out.best = p.evaluate(out.result.best_x.data());
  Mission flown = o.base;
  flown.scenario = o.scenarios[0].scenario;
  out.initial_runs.push_back(run_mission(flown));
  const NamedGains best = p.gains_at(out.result.best_x.data());
  for (const GainSpec& g : best.specs()) flown.gains.emplace_back(g.name, g.value);
  out.best_runs.push_back(run_mission(flown));
  out.initial_analysis = p.analyze(z0.data());
  out.best_analysis = p.analyze(out.result.best_x.data());
  Scenario held_out = quadtune::testing::gentle();
  held_out.name = "gentle-held-out";
  out.validation = validate_gains(o.base, p.plants(), {held_out}, p.start_gains(), best);
  const TuneReportView v = read_tune_report(through_text(tune_report(out)), "t.json");
  CHECK(v.law == "cascade-pid");
  CHECK(v.scenarios == std::vector<std::string>{"gentle"});
  CHECK(v.evaluations == out.result.evaluations);
  CHECK(v.initial_cost == out.initial.cost);
  CHECK(v.best_cost == out.best.cost);
  CHECK(v.best_cost <= v.initial_cost);
  // Every gain of the law, before (Table 3.3) and after.
  const NamedGains defaults = CascadePid::default_gains();
  REQUIRE(v.initial_gains.size() == defaults.size());
  for (size_t k = 0; k < defaults.size(); ++k) {
    CHECK(v.initial_gains[k].first == defaults.specs()[k].name);
    CHECK(v.initial_gains[k].second == defaults.specs()[k].value);
    CHECK(v.best_gains[k].second == best.specs()[k].value);
  }
  REQUIRE_FALSE(v.history.empty());
  CHECK(v.history.back()[2] == Approx(out.result.best_cost));
  REQUIRE(v.flights.size() == 1);
  CHECK(v.flights[0].initial.metrics.position_itae == out.initial_runs[0].metrics.position.itae);
  CHECK(v.flights[0].best.metrics.position_itae == out.best_runs[0].metrics.position.itae);
  REQUIRE(v.constraints.size() == 1);
  CHECK(v.constraints[0].name == "max_tilt_deg");
  CHECK(v.constraints[0].sense == "<=");
  CHECK(v.constraints[0].bound == 30.0);
  REQUIRE(v.best_margins);
  REQUIRE(v.best_margins->loops.size() == 6);
  CHECK(v.best_margins->stable == out.best_analysis->stable);
  CHECK(v.best_margins->loops[1].phase_margin_deg ==
        out.best_analysis->loops[1].margins.phase_margin_deg);
  REQUIRE(v.validation.size() == 1);
  CHECK(v.validation[0].scenario == "gentle-held-out");
  REQUIRE(v.validation[0].plants.size() == 1);
  CHECK(v.validation[0].plants[0].best.metrics.position_itae ==
        out.validation[0].flights[0].best.metrics.position.itae);
  CHECK(v.regressed == any_regressed(out.validation));
}

TEST_CASE("The comparison report reads back as its cells", "[io][report][bench]") {
  ComparisonOptions o;
  o.entries = {{"pid", ControllerKind::kPid, {}, "Table 3.3"},
               {"backstepping", ControllerKind::kBackstepping, {}, "defaults"}};
  o.scenarios = {quadtune::testing::gentle()};
  o.robust.samples = 2;
  o.robust.seed = 3;
  const ComparisonResult r = run_comparison(o, {}, nullptr);
  const ComparisonReportView v =
      read_comparison_report(through_text(comparison_report(o, r, 1)), "c.json");
  CHECK(v.simulations == 6);  // 2 entries x 1 scenario x 3 plants
  CHECK(v.plants == 3);
  REQUIRE(v.results.size() == r.cells.size());
  for (size_t k = 0; k < r.cells.size(); ++k) {
    const ComparisonCell& c = r.cells[k];
    CHECK(v.results[k].entry == o.entries[c.entry].label);
    CHECK(v.results[k].scenario == "gentle");
    CHECK(v.results[k].itae_mean == c.itae.mean);
    CHECK(v.results[k].itae_worst == c.itae.worst);
    CHECK(v.results[k].itae_p50 == c.itae.p50);
    CHECK(v.results[k].itae_p95 == c.itae.p95);
    CHECK(v.results[k].itae_p99 == c.itae.p99);
    CHECK(v.results[k].position_rms_p95 == c.position_rms_m.p95);
    CHECK(v.results[k].position_rms_mean == c.position_rms_m.mean);
    CHECK(v.results[k].failure_rate == c.failure_rate);
  }
}

TEST_CASE("Report readers name the file and JSON path of what is wrong", "[io][report]") {
  Mission m;
  m.scenario.duration_s = 1.0;
  nlohmann::ordered_json j = through_text(sim_report(m, run_mission(m)));
  j["metrics"]["position"]["itae"] = "big";
  CHECK_THROWS_WITH(read_sim_report(j, "s.json"),
                    "s.json: /metrics/position/itae: expected a number");
  j["metrics"].erase("yaw");
  j["metrics"]["position"]["itae"] = 1.0;
  CHECK_THROWS_WITH(read_sim_report(j, "s.json"), "s.json: /metrics/yaw/rms: missing");
}

// A long trajectory is read as a stream and thinned: of N rows every k-th is kept, k = ⌈N /
// kMaxCsvRowsKept⌉ from the size (all rows here are alike in length), and the last row always.
TEST_CASE("A long trajectory CSV keeps every k-th row and the last", "[report]") {
  const size_t n = 2 * kMaxCsvRowsKept + 1001;  // k = 3
  std::string text = "t,x\n";
  for (size_t i = 0; i < n; ++i) {
    char row[40];
    std::snprintf(row, sizeof row, "%07zu,%07zu\n", i, 2 * i);
    text += row;
  }
  const TrajectoryCsvView c = read_trajectory_csv(text, "long.csv");
  const size_t kept = (n + 2) / 3;  // rows 0, 3, 6, ... below n
  REQUIRE(c.data[0].size() == kept + ((n - 1) % 3 != 0 ? 1 : 0));
  CHECK(c.data[0][1] == 3.0);
  CHECK(c.data[1][1] == 6.0);
  CHECK(c.data[0].back() == static_cast<double>(n - 1));  // the last row, kept
  // A short one is kept whole.
  const TrajectoryCsvView s = read_trajectory_csv("t,x\n0,1\n0.5,2\n1,3\n", "short.csv");
  CHECK(s.data[0].size() == 3);
  CHECK(s.data[1][2] == 3.0);
}
