#include "sections.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>

#include "quadtune/io/files.hpp"
#include "quadtune/io/input_error.hpp"
#include "quadtune/io/report_readers.hpp"
#include "quadtune/linear/loop_response.hpp"
#include "quadtune/linear/state_space.hpp"
#include "svg_plot.hpp"

namespace quadtune::report {
namespace {

using json = nlohmann::ordered_json;
constexpr double kPi = std::numbers::pi;

Series series(const std::string& title, const std::vector<double>& x, const std::vector<double>& y,
              const std::string& style = "lines") {
  Series s;
  s.title = title;
  s.x = x;
  s.y = y;
  s.style = style;
  return s;
}

}  // namespace

Csv read_csv(const std::string& path) {
  return read_trajectory_csv_file(path);
}

void add_sim(Document& d, const json& sim, const std::string& file, const Csv* traj,
             const std::string& stem) {
  const SimReportView v = read_sim_report(sim, file);
  d.heading(2, "Simulation: " + v.law + " on " + v.scenario + " (" + file + ")");
  const FlightMetricsView& m = v.flight.metrics;
  std::vector<std::vector<std::string>> rows;
  rows.push_back(
      {"failed", v.flight.failed ? "yes, at " + fmt(v.flight.failure_time_s) + " s" : "no"});
  if (m.quadrotor) {
    rows.push_back({"position ITAE [m s²]", fmt(m.position_itae)});
    rows.push_back({"position RMS [m]", fmt(m.position_rms_m)});
    rows.push_back({"final position error [m]", fmt(m.final_position_error_m)});
    rows.push_back({"yaw RMS [rad]", fmt(m.yaw_rms_rad)});
    rows.push_back({"peak tilt [deg]", fmt(m.max_tilt_deg)});
    rows.push_back({"saturation fraction", fmt(m.saturation_fraction)});
  } else {
    rows.push_back({"tracking RMS", fmt(m.tracking_rms)});
    rows.push_back({"final tracking error", fmt(m.final_tracking_error)});
  }
  d.table({"metric", "value"}, rows);
  if (!v.estimates.empty()) {
    std::vector<std::vector<std::string>> est;
    for (const SimReportView::Estimate& e : v.estimates)
      est.push_back({e.name, fmt(e.final_value), fmt(e.true_value)});
    d.table({"estimate", "final", "true"}, est);
  }
  if (traj) {
    // The CSV must be this run's: its estimate columns are the report's estimates.
    for (const SimReportView::Estimate& e : v.estimates)
      if (!traj->column(e.name + "_hat"))
        throw InputError(traj->file + ": line 1: no column \"" + e.name +
                         "_hat\" for the estimate " + "in " + file +
                         " (is it the trajectory of another run?)");
    for (const std::string& c : traj->columns)
      if (c.size() > 4 && c.substr(c.size() - 4) == "_hat") {
        bool known = false;
        for (const SimReportView::Estimate& e : v.estimates) known = known || e.name + "_hat" == c;
        if (!known)
          throw InputError(traj->file + ": line 1: column \"" + c + "\" is an estimate " + file +
                           " (" + v.law + ") does not have (is it the trajectory of another run?)");
      }
    add_trajectory(d, *traj, &v, stem);
  }
}

void add_trajectory(Document& d, const Csv& c, const SimReportView* sim, const std::string& stem) {
  const std::vector<double>* t = c.column("t");
  auto col = [&](const std::string& n) -> const std::vector<double>& {
    const std::vector<double>* v = c.column(n);
    if (!v) throw InputError(c.file + ": line 1: missing column \"" + n + "\"");
    return *v;
  };
  if (!sim) d.heading(2, "Trajectory (" + c.file + ")");
  if (c.column("x")) {
    std::vector<Panel> panels;
    for (const char* a : {"x", "y", "z"}) {
      Panel p;
      p.title = std::string(a) + " against its reference";
      p.xlabel = "time t [s]";
      p.ylabel = std::string(a) + " [m]";
      p.series = {series(a, *t, col(a)),
                  series(std::string(a) + " reference", *t, col(std::string(a) + "_ref"))};
      p.series[1].width = 1;
      panels.push_back(p);
    }
    d.figure(stem + "-position", render_svg(panels, 900, 760),
             "Position per axis against its reference");
    Panel top, side;
    top.title = "top view";
    top.xlabel = "x [m]";
    top.ylabel = "y [m]";
    top.equal_axes = true;
    top.series = {series("path", col("x"), col("y")),
                  series("reference", col("x_ref"), col("y_ref"))};
    side.title = "side view";
    side.xlabel = "x [m]";
    side.ylabel = "z [m]";
    side.series = {series("path", col("x"), col("z")),
                   series("reference", col("x_ref"), col("z_ref"))};
    d.figure(stem + "-path", render_svg({top, side}, 900, 900), "Path: top and side views");
    Panel att;
    att.title = "attitude";
    att.xlabel = "time t [s]";
    att.ylabel = "angle [rad]";
    att.series = {series("φ roll", *t, col("phi")),  series("θ pitch", *t, col("theta")),
                  series("ψ yaw", *t, col("psi")),   series("φ_d", *t, col("phi_d")),
                  series("θ_d", *t, col("theta_d")), series("ψ reference", *t, col("psi_ref"))};
    for (size_t k = 3; k < att.series.size(); ++k) att.series[k].width = 1;
    d.figure(stem + "-attitude", render_svg({att}, 900, 420), "Attitude and its set-points");
    Panel u1, u23, u4;
    u1.title = "collective thrust";
    u1.xlabel = u23.xlabel = u4.xlabel = "time t [s]";
    u1.ylabel = "U1 [N]";
    u1.series = {series("U1", *t, col("U1"))};
    u23.title = "roll and pitch forces";
    u23.ylabel = "U2, U3 [N]";
    u23.series = {series("U2", *t, col("U2")), series("U3", *t, col("U3"))};
    u4.title = "yaw torque";
    u4.ylabel = "U4 [N m]";
    u4.series = {series("U4", *t, col("U4"))};
    d.figure(stem + "-inputs", render_svg({u1, u23, u4}, 900, 760), "Virtual inputs U1 … U4");
    Panel w, v;
    w.title = "rotor speeds";
    w.xlabel = v.xlabel = "time t [s]";
    w.ylabel = "ω [rad/s]";
    v.title = "motor voltages";
    v.ylabel = "V [V]";
    for (int i = 1; i <= 4; ++i) {
      w.series.push_back(series("ω" + std::to_string(i), *t, col("w" + std::to_string(i))));
      v.series.push_back(series("V" + std::to_string(i), *t, col("V" + std::to_string(i))));
    }
    d.figure(stem + "-rotors", render_svg({w, v}, 900, 640), "Rotor speeds and voltages");
  }
  std::vector<Panel> est;
  for (const std::string& name : c.columns) {
    if (name.size() < 5 || name.substr(name.size() - 4) != "_hat") continue;
    const std::string base = name.substr(0, name.size() - 4);
    Panel p;
    p.title = base;
    p.xlabel = "time t [s]";
    p.ylabel = base;
    p.series = {series(base + " estimate", *t, col(name))};
    if (sim)
      for (const SimReportView::Estimate& e : sim->estimates)
        if (e.name == base)
          p.series.push_back(
              series(base + " true", {t->front(), t->back()}, {e.true_value, e.true_value}));
    est.push_back(p);
  }
  if (!est.empty())
    d.figure(stem + "-estimates",
             render_svg(est, 900, static_cast<int>(std::min<size_t>(est.size(), 14) * 220)),
             "Adaptive estimates against their true values");
}

void add_validation(Document& d, const TuneReportView& v);

void add_tune(Document& d, const json& j, const std::string& file, const std::string& stem) {
  const TuneReportView v = read_tune_report(j, file);
  std::string scenarios;
  for (const std::string& s : v.scenarios) scenarios += (scenarios.empty() ? "" : ", ") + s;
  d.heading(2, "Tuning: " + v.law + " on " + scenarios + " (" + file + ")");
  const double j0 = v.initial_cost, j1 = v.best_cost;
  d.paragraph("Optimizer " + v.optimizer + ", " + fmt(v.evaluations) + " evaluations in " +
              fmt(v.elapsed_s, 3) + " s on " + fmt(v.threads) + " thread(s), " +
              v.termination_reason + ". Cost J " + fmt(j0) + " → " + fmt(j1) + " (" +
              fmt(100.0 * (1.0 - j1 / j0), 3) + " % lower).");
  std::vector<std::vector<std::string>> rows;
  for (size_t k = 0; k < v.initial_gains.size(); ++k) {
    const double a = v.initial_gains[k].second, b = v.best_gains[k].second;
    rows.push_back({v.initial_gains[k].first, fmt(a), fmt(b),
                    a != 0.0 ? fmt(100.0 * (b / a - 1.0), 3) + " %" : "—"});
  }
  d.table({"gain", "before", "after", "change"}, rows);
  std::vector<double> n, cost, best;
  for (const std::array<double, 3>& h : v.history) {
    n.push_back(h[0]);
    cost.push_back(h[1]);
    best.push_back(h[2]);
  }
  Panel p;
  p.title = "convergence";
  p.xlabel = "evaluation";
  p.ylabel = "cost J";
  p.logy = true;
  p.series = {series("J of each evaluation", n, cost, "points"), series("best so far", n, best)};
  p.series[0].width = 1;
  d.figure(stem + "-convergence", render_svg({p}, 900, 420), "Optimizer convergence");
  std::vector<std::vector<std::string>> flights;
  for (const TuneReportView::Flights& f : v.flights) {
    const FlightMetricsView &a = f.initial.metrics, &b = f.best.metrics;
    flights.push_back({f.scenario + " ITAE [m s²]", fmt(a.position_itae), fmt(b.position_itae)});
    flights.push_back({f.scenario + " RMS [m]", fmt(a.position_rms_m), fmt(b.position_rms_m)});
    flights.push_back({f.scenario + " peak tilt [deg]", fmt(a.max_tilt_deg), fmt(b.max_tilt_deg)});
    flights.push_back(
        {f.scenario + " saturation", fmt(a.saturation_fraction), fmt(b.saturation_fraction)});
  }
  d.table({"scenario, metric", "before", "after"}, flights);
  if (!v.constraints.empty()) {
    std::vector<std::vector<std::string>> c;
    for (const TuneReportView::Constraint& x : v.constraints)
      c.push_back(
          {x.name + " " + x.sense + " " + fmt(x.bound), fmt(x.value), x.met ? "met" : "NOT met"});
    d.table({"constraint", "value", "status"}, c);
  }
  if (v.initial_margins && v.best_margins) {
    std::vector<std::vector<std::string>> mr;
    const std::vector<LoopMarginsView>& a = v.initial_margins->loops;
    const std::vector<LoopMarginsView>& b = v.best_margins->loops;
    for (size_t k = 0; k < a.size() && k < b.size(); ++k)
      mr.push_back({a[k].name, fmt(a[k].phase_margin_deg, 3), fmt(b[k].phase_margin_deg, 3),
                    fmt(a[k].gain_margin_db, 3), fmt(b[k].gain_margin_db, 3)});
    d.table({"loop", "PM before [deg]", "PM after [deg]", "GM before [dB]", "GM after [dB]"}, mr);
    d.paragraph(std::string("Closed loop at hover: ") +
                (v.initial_margins->stable ? "stable" : "unstable") + " before, " +
                (v.best_margins->stable ? "stable" : "unstable") + " after.");
  }
  if (!v.validation.empty()) add_validation(d, v);
}

// The validation block of a tune report: each scenario not tuned on, on every plant,
// before and after, with the regression verdict.
void add_validation(Document& d, const TuneReportView& v) {
  d.heading(3, "Validation on scenarios not tuned on");
  d.paragraph(v.regressed ? "REGRESSION: the tuned gains track worse than the start on at least "
                            "one validation flight (see the rows marked below)."
                          : "The tuned gains track no worse than the start on every validation "
                            "scenario and plant (position ITAE, no new failure).");
  std::vector<std::vector<std::string>> rows;
  for (const TuneReportView::Validation& s : v.validation)
    for (size_t p = 0; p < s.plants.size(); ++p) {
      const TuneReportView::ValidationFlight& f = s.plants[p];
      auto metric = [](const FlightView& x, double value) {
        return x.failed ? std::string("failed") : fmt(value);
      };
      rows.push_back({s.scenario, p == 0 ? "nominal" : "sample " + std::to_string(p),
                      metric(f.initial, f.initial.metrics.position_itae),
                      metric(f.best, f.best.metrics.position_itae),
                      metric(f.initial, f.initial.metrics.max_tilt_deg),
                      metric(f.best, f.best.metrics.max_tilt_deg),
                      f.regressed ? "WORSE: " + f.why : "no worse"});
    }
  d.table({"scenario", "plant", "ITAE before [m s²]", "ITAE after [m s²]", "peak tilt before [deg]",
           "peak tilt after [deg]", "verdict"},
          rows);
}

void add_linearize(Document& d, const json& j, const std::string& file, const std::string& stem) {
  const LinearizeReportView v = read_linearize_report(j, file);
  d.heading(2, "Linearization at hover: " + v.law);
  d.paragraph(std::string("The closed loop is ") + (v.stable ? "stable" : "UNSTABLE") + " (" +
              std::to_string(v.eigenvalues.size()) + " states). Least stable eigenvalues:");
  std::vector<std::vector<std::string>> er;
  for (size_t k = 0; k < v.eigenvalues.size() && k < 8; ++k)
    er.push_back(
        {fmt(v.eigenvalues[k].real()), fmt(v.eigenvalues[k].imag()), fmt(v.damping_ratios[k], 3)});
  d.table({"Re λ [1/s]", "Im λ [rad/s]", "damping ζ"}, er);
  std::vector<std::vector<std::string>> rows;
  for (const LinearizeReportView::Loop& l : v.loops) {
    const LoopMarginsView& m = l.margins;
    rows.push_back({m.name + " (" + m.break_at + ")", fmt(m.gain_margin_db, 3),
                    fmt(m.phase_crossover_rad_s, 3), fmt(m.phase_margin_deg, 3),
                    fmt(m.gain_crossover_rad_s, 3), fmt(m.delay_margin_s, 3),
                    fmt(m.disk_margin_alpha, 3)});
  }
  d.table({"loop (break)", "GM [dB]", "at [rad/s]", "PM [deg]", "at [rad/s]", "delay margin [s]",
           "disk α"},
          rows);
  for (const LinearizeReportView::Loop& l : v.loops) {
    const std::string& name = l.margins.name;
    const StateSpace& L = l.loop_transfer;
    if (!(L.A.allFinite() && L.B.allFinite() && L.C.allFinite() && L.D.allFinite())) {
      d.paragraph("Loop " + name + ": its L(s) has entries that are not finite numbers (null in " +
                  "the report), so it has no frequency response to draw.");
      continue;
    }
    const LoopResponse response = loop_response(L);
    const std::vector<double>&w = response.frequency_rad_s, &mag = response.magnitude_db,
          &phase = response.phase_deg, &re = response.real, &im = response.imag;
    Panel pm, pp;
    pm.title = "|L(jω)|, loop " + name;
    pm.xlabel = pp.xlabel = "frequency ω [rad/s]";
    pm.ylabel = "magnitude [dB]";
    pm.logx = pp.logx = true;
    pm.series = {series("|L|", w, mag), series("0 dB", {w.front(), w.back()}, {0.0, 0.0})};
    pm.series[1].width = 1;
    pp.title = "∠L(jω)";
    pp.ylabel = "phase [deg]";
    pp.series = {series("∠L", w, phase), series("−180°", {w.front(), w.back()}, {-180.0, -180.0})};
    pp.series[1].width = 1;
    const double wgc = l.margins.gain_crossover_rad_s;
    const double wpc = l.margins.phase_crossover_rad_s;
    if (std::isfinite(wgc)) {
      const Marker m{wgc, "PM " + fmt(l.margins.phase_margin_deg, 3) + "°"};
      pm.markers.push_back(m);
      pp.markers.push_back(m);
    }
    if (std::isfinite(wpc)) {
      const Marker m{wpc, "GM " + fmt(l.margins.gain_margin_db, 3) + " dB"};
      pm.markers.push_back(m);
      pp.markers.push_back(m);
    }
    d.figure(
        stem + "-bode-" + name, render_svg({pm, pp}, 900, 640),
        "Bode plot of the " + name + " loop broken at " + l.margins.break_at + ", margins marked");
    Panel ny;
    ny.title = "Nyquist plot, loop " + name;
    ny.xlabel = "Re L(jω)";
    ny.ylabel = "Im L(jω)";
    ny.equal_axes = true;
    ny.has_xrange = ny.has_yrange = true;
    ny.xmin = -3.0, ny.xmax = 2.0, ny.ymin = -2.5, ny.ymax = 2.5;
    std::vector<double> cre, cim, mre, mim;
    for (int i = 0; i <= 200; ++i) {
      cre.push_back(std::cos(2 * kPi * i / 200));
      cim.push_back(std::sin(2 * kPi * i / 200));
    }
    for (size_t i = 0; i < re.size(); ++i) mre.push_back(re[i]), mim.push_back(-im[i]);
    ny.series = {series("L(jω), ω > 0", re, im), series("ω < 0", mre, mim),
                 series("unit circle", cre, cim)};
    ny.series[1].width = 1;
    ny.series[2].width = 1;
    ny.points = {{-1.0, 0.0}};
    ny.points_title = "−1";
    d.figure(stem + "-nyquist-" + name, render_svg({ny}, 700, 640),
             "Nyquist plot of the " + name + " loop (zoomed on the critical point)");
  }
}

void add_comparison(Document& d, const json& j, const std::string& file, const std::string& stem) {
  const ComparisonReportView v = read_comparison_report(j, file);
  d.heading(2, "Controller comparison");
  d.paragraph(fmt(v.simulations) + " simulations (" + std::to_string(v.plants) +
              " plant(s) per scenario) in " + fmt(v.elapsed_s, 3) + " s on " + fmt(v.threads) +
              " thread(s).");
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> entries, scenarios;
  std::map<std::pair<std::string, std::string>, double> itae;
  for (const ComparisonReportView::Cell& c : v.results) {
    if (std::find(entries.begin(), entries.end(), c.entry) == entries.end())
      entries.push_back(c.entry);
    if (std::find(scenarios.begin(), scenarios.end(), c.scenario) == scenarios.end())
      scenarios.push_back(c.scenario);
    itae[{c.entry, c.scenario}] = c.itae_mean;
    rows.push_back({c.entry, c.scenario, fmt(c.itae_mean), fmt(c.itae_p50), fmt(c.itae_p95),
                    fmt(c.itae_p99), fmt(c.itae_worst), fmt(c.position_rms_mean, 3),
                    fmt(c.position_rms_p95, 3), fmt(c.yaw_rms_mean, 3), fmt(c.effort_mean),
                    fmt(100.0 * c.failure_rate, 3) + " %"});
  }
  d.table(
      {"controller", "scenario", "ITAE mean [m s²]", "ITAE p50", "ITAE p95", "ITAE p99",
       "ITAE worst", "RMS mean [m]", "RMS p95 [m]", "yaw RMS [rad]", "effort [V² s]", "failures"},
      rows);
  d.paragraph(
      "Percentiles are nearest-rank over the flights that did not fail, within 0.5 % of "
      "the exact value (a log-binned sketch: memory does not grow with the sample "
      "count); mean and worst are exact.");
  Panel p;
  p.title = "mean position ITAE per scenario";
  p.xlabel = "scenario";
  p.ylabel = "ITAE [m s²]";
  p.logy = true;
  const double width = 0.8 / static_cast<double>(std::max<size_t>(entries.size(), 1));
  for (size_t e = 0; e < entries.size(); ++e) {
    Series s;
    s.title = entries[e];
    s.style = "boxes";
    s.width = 1;
    for (size_t k = 0; k < scenarios.size(); ++k) {
      s.x.push_back(static_cast<double>(k) - 0.4 + width * (e + 0.5));
      s.y.push_back(itae[{entries[e], scenarios[k]}]);
    }
    p.series.push_back(s);
  }
  for (size_t k = 0; k < scenarios.size(); ++k)
    p.markers.push_back({static_cast<double>(k) + 0.5, ""});
  std::string labels;
  for (size_t k = 0; k < scenarios.size(); ++k)
    labels += (k ? ", " : "") + std::to_string(k) + ": " + scenarios[k];
  p.xlabel = "scenario (" + labels + ")";
  p.box_width = width;
  p.has_xrange = true;
  p.xmin = -0.6;
  p.xmax = static_cast<double>(scenarios.size()) - 0.4;
  d.figure(stem + "-comparison", render_svg({p}, 1000, 480),
           "Mean position ITAE of each controller on each scenario (log scale)");
}

}  // namespace quadtune::report
