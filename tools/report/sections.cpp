#include "sections.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>

#include "quadtune/io/input_error.hpp"
#include "quadtune/linear/loop_response.hpp"
#include "quadtune/linear/state_space.hpp"
#include "svg_plot.hpp"

namespace quadtune::report {
namespace {

using json = nlohmann::ordered_json;
constexpr double kPi = std::numbers::pi;

// The value at a JSON pointer, or InputError naming file and path.
const json& at(const json& j, const std::string& pointer, const std::string& file) {
  try {
    return j.at(json::json_pointer(pointer));
  } catch (const json::exception&) {
    throw InputError(file + ": " + pointer + ": missing");
  }
}

double number(const json& j, const std::string& pointer, const std::string& file) {
  const json& v = at(j, pointer, file);
  if (v.is_null()) return std::nan("");
  if (!v.is_number()) throw InputError(file + ": " + pointer + ": expected a number");
  return v.get<double>();
}

bool boolean(const json& j, const std::string& pointer, const std::string& file) {
  const json& v = at(j, pointer, file);
  if (!v.is_boolean()) throw InputError(file + ": " + pointer + ": expected true or false");
  return v.get<bool>();
}

std::string text(const json& j, const std::string& pointer, const std::string& file) {
  const json& v = at(j, pointer, file);
  if (!v.is_string()) throw InputError(file + ": " + pointer + ": expected a string");
  return v.get<std::string>();
}

const json& array(const json& j, const std::string& pointer, const std::string& file) {
  const json& v = at(j, pointer, file);
  if (!v.is_array()) throw InputError(file + ": " + pointer + ": expected an array");
  return v;
}

Eigen::MatrixXd matrix(const json& rows, const std::string& file, const std::string& pointer) {
  if (!rows.is_array()) throw InputError(file + ": " + pointer + ": expected an array of rows");
  const int r = static_cast<int>(rows.size());
  const int c = r > 0 && rows[0].is_array() ? static_cast<int>(rows[0].size()) : 0;
  Eigen::MatrixXd m(r, c);
  for (int i = 0; i < r; ++i) {
    if (!rows[i].is_array() || static_cast<int>(rows[i].size()) != c)
      throw InputError(file + ": " + pointer + "/" + std::to_string(i) + ": ragged matrix");
    for (int k = 0; k < c; ++k) {
      if (!rows[i][k].is_number())
        throw InputError(file + ": " + pointer + "/" + std::to_string(i) + ": not a number");
      m(i, k) = rows[i][k].get<double>();
    }
  }
  return m;
}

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

const std::vector<double>* Csv::column(const std::string& name) const {
  for (size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == name) return &data[i];
  return nullptr;
}

Csv read_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot be read");
  Csv c;
  c.file = path;
  std::string line;
  if (!std::getline(in, line)) throw InputError(path + ": empty file");
  std::stringstream hs(line);
  for (std::string name; std::getline(hs, name, ',');) c.columns.push_back(name);
  if (c.columns.empty() || c.columns[0] != "t")
    throw InputError(path + ": line 1: expected a header starting with t (a quadtune trajectory)");
  c.data.resize(c.columns.size());
  int number = 1;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty()) continue;
    std::stringstream ls(line);
    size_t k = 0;
    for (std::string cell; std::getline(ls, cell, ','); ++k) {
      char* end = nullptr;
      const double v = std::strtod(cell.c_str(), &end);
      if (k >= c.columns.size() || cell.empty() || *end != '\0')
        throw InputError(path + ": line " + std::to_string(number) + ": bad value \"" + cell +
                         "\"");
      c.data[k].push_back(v);
    }
    if (k != c.columns.size())
      throw InputError(path + ": line " + std::to_string(number) + ": expected " +
                       std::to_string(c.columns.size()) + " values");
  }
  return c;
}

void add_sim(Document& d, const json& sim, const std::string& file, const Csv* traj,
             const std::string& stem) {
  const std::string law = at(sim, "/law", file).get<std::string>();
  const std::string scenario = at(sim, "/scenario", file).get<std::string>();
  d.heading(2, "Simulation: " + law + " on " + scenario + " (" + file + ")");
  const bool failed = at(sim, "/failed", file).get<bool>();
  const json& m = at(sim, "/metrics", file);
  std::vector<std::vector<std::string>> rows;
  rows.push_back(
      {"failed", failed ? "yes, at " + fmt(number(sim, "/failure_time_s", file)) + " s" : "no"});
  if (m.contains("position")) {
    rows.push_back({"position ITAE [m s²]", fmt(number(m, "/position/itae", file))});
    rows.push_back({"position RMS [m]", fmt(number(m, "/position/rms", file))});
    rows.push_back({"final position error [m]", fmt(number(m, "/final_position_error_m", file))});
    rows.push_back({"yaw RMS [rad]", fmt(number(m, "/yaw/rms", file))});
    rows.push_back({"peak tilt [deg]", fmt(number(m, "/max_tilt_deg", file))});
    rows.push_back({"saturation fraction", fmt(number(m, "/saturation_fraction", file))});
  } else {
    rows.push_back({"tracking RMS", fmt(number(m, "/tracking/rms", file))});
    rows.push_back({"final tracking error", fmt(number(m, "/final_tracking_error", file))});
  }
  d.table({"metric", "value"}, rows);
  if (sim.contains("estimates")) {
    std::vector<std::vector<std::string>> est;
    for (auto it = sim["estimates"].begin(); it != sim["estimates"].end(); ++it)
      est.push_back({it.key(), fmt(number(*it, "/final", file)), fmt(number(*it, "/true", file))});
    d.table({"estimate", "final", "true"}, est);
  }
  if (traj) add_trajectory(d, *traj, &sim, stem);
}

void add_trajectory(Document& d, const Csv& c, const json* sim, const std::string& stem) {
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
    if (sim && sim->contains("estimates") && (*sim)["estimates"].contains(base)) {
      const double truth = number(*sim, "/estimates/" + base + "/true", c.file);
      p.series.push_back(series(base + " true", {t->front(), t->back()}, {truth, truth}));
    }
    est.push_back(p);
  }
  if (!est.empty())
    d.figure(stem + "-estimates",
             render_svg(est, 900, static_cast<int>(std::min<size_t>(est.size(), 14) * 220)),
             "Adaptive estimates against their true values");
}

void add_validation(Document& d, const json& j, const std::string& file);

void add_tune(Document& d, const json& j, const std::string& file, const std::string& stem) {
  std::string scenarios;
  for (const json& s : at(j, "/scenarios", file))
    scenarios += (scenarios.empty() ? "" : ", ") + s.at("name").get<std::string>();
  d.heading(2, "Tuning: " + at(j, "/law", file).get<std::string>() + " on " + scenarios + " (" +
                   file + ")");
  const double j0 = number(j, "/initial/cost", file), j1 = number(j, "/best/cost", file);
  d.paragraph("Optimizer " + at(j, "/optimizer", file).get<std::string>() + ", " +
              fmt(number(j, "/evaluations", file)) + " evaluations in " +
              fmt(number(j, "/elapsed_s", file), 3) + " s on " + fmt(number(j, "/threads", file)) +
              " thread(s), " + at(j, "/termination/reason", file).get<std::string>() + ". Cost J " +
              fmt(j0) + " → " + fmt(j1) + " (" + fmt(100.0 * (1.0 - j1 / j0), 3) + " % lower).");
  const json& g0 = at(j, "/initial/gains", file);
  const json& g1 = at(j, "/best/gains", file);
  std::vector<std::vector<std::string>> rows;
  for (auto it = g0.begin(); it != g0.end(); ++it) {
    const double a = it->get<double>(), b = number(g1, "/" + it.key(), file);
    rows.push_back(
        {it.key(), fmt(a), fmt(b), a != 0.0 ? fmt(100.0 * (b / a - 1.0), 3) + " %" : "—"});
  }
  d.table({"gain", "before", "after", "change"}, rows);
  std::vector<double> n, cost, best;
  for (const json& h : at(j, "/history", file)) {
    n.push_back(h.at(0).get<double>());
    cost.push_back(h.at(1).get<double>());
    best.push_back(h.at(2).get<double>());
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
  const json& m0 = at(j, "/initial/metrics", file);
  const json& m1 = at(j, "/best/metrics", file);
  for (auto it = m0.begin(); it != m0.end(); ++it) {
    const std::string s = "/" + it.key();
    for (const auto& [label, pointer] : std::vector<std::pair<std::string, std::string>>{
             {"ITAE [m s²]", "/metrics/position/itae"},
             {"RMS [m]", "/metrics/position/rms"},
             {"peak tilt [deg]", "/metrics/max_tilt_deg"},
             {"saturation", "/metrics/saturation_fraction"}})
      flights.push_back({it.key() + " " + label, fmt(number(m0, s + pointer, file)),
                         fmt(number(m1, s + pointer, file))});
  }
  d.table({"scenario, metric", "before", "after"}, flights);
  if (j.contains("constraints") && !j["constraints"].empty()) {
    std::vector<std::vector<std::string>> c;
    for (const json& x : j["constraints"])
      c.push_back({x.at("name").get<std::string>() + " " + x.at("sense").get<std::string>() + " " +
                       fmt(x.at("bound").get<double>()),
                   fmt(x.at("value").get<double>()), x.at("met").get<bool>() ? "met" : "NOT met"});
    d.table({"constraint", "value", "status"}, c);
  }
  if (j.contains("best") && j["best"].contains("margins") && !j["best"]["margins"].is_null() &&
      !at(j, "/initial/margins", file).is_null()) {
    std::vector<std::vector<std::string>> mr;
    const json& a = at(j, "/initial/margins/loops", file);
    const json& b = at(j, "/best/margins/loops", file);
    for (size_t k = 0; k < a.size() && k < b.size(); ++k)
      mr.push_back({a[k].at("name").get<std::string>(),
                    fmt(number(a[k], "/phase_margin_deg", file), 3),
                    fmt(number(b[k], "/phase_margin_deg", file), 3),
                    fmt(number(a[k], "/gain_margin_db", file), 3),
                    fmt(number(b[k], "/gain_margin_db", file), 3)});
    d.table({"loop", "PM before [deg]", "PM after [deg]", "GM before [dB]", "GM after [dB]"}, mr);
    d.paragraph(
        std::string("Closed loop at hover: ") +
        (at(j, "/initial/margins/stable", file).get<bool>() ? "stable" : "unstable") + " before, " +
        (at(j, "/best/margins/stable", file).get<bool>() ? "stable" : "unstable") + " after.");
  }
  if (j.contains("validation") && !array(j, "/validation", file).empty())
    add_validation(d, j, file);
}

// The validation block of a tune report (issue 10): each scenario not tuned on, on every plant,
// before and after, with the regression verdict.
void add_validation(Document& d, const json& j, const std::string& file) {
  const json& v = array(j, "/validation", file);
  const bool regressed = boolean(j, "/regressed", file);
  d.heading(3, "Validation on scenarios not tuned on");
  d.paragraph(regressed ? "REGRESSION: the tuned gains track worse than the start on at least "
                          "one validation flight (see the rows marked below)."
                        : "The tuned gains track no worse than the start on every validation "
                          "scenario and plant (position ITAE, no new failure).");
  std::vector<std::vector<std::string>> rows;
  for (size_t k = 0; k < v.size(); ++k) {
    const std::string base = "/validation/" + std::to_string(k);
    const std::string name = text(j, base + "/scenario", file);
    const json& plants = array(j, base + "/plants", file);
    for (size_t p = 0; p < plants.size(); ++p) {
      const std::string pb = base + "/plants/" + std::to_string(p);
      auto metric = [&](const std::string& which, const std::string& m) {
        return boolean(j, pb + "/" + which + "/failed", file)
                   ? std::string("failed")
                   : fmt(number(j, pb + "/" + which + "/metrics/" + m, file));
      };
      rows.push_back({name, p == 0 ? "nominal" : "sample " + std::to_string(p),
                      metric("initial", "position/itae"), metric("best", "position/itae"),
                      metric("initial", "max_tilt_deg"), metric("best", "max_tilt_deg"),
                      boolean(j, pb + "/regressed", file) ? "WORSE: " + text(j, pb + "/why", file)
                                                          : "no worse"});
    }
  }
  d.table({"scenario", "plant", "ITAE before [m s²]", "ITAE after [m s²]", "peak tilt before [deg]",
           "peak tilt after [deg]", "verdict"},
          rows);
}

void add_linearize(Document& d, const json& j, const std::string& file, const std::string& stem) {
  d.heading(2, "Linearization at hover: " + at(j, "/law", file).get<std::string>());
  const bool stable = at(j, "/closed_loop/stable", file).get<bool>();
  const json& eig = at(j, "/closed_loop/eigenvalues", file);
  d.paragraph(std::string("The closed loop is ") + (stable ? "stable" : "UNSTABLE") + " (" +
              std::to_string(eig.size()) + " states). Least stable eigenvalues:");
  std::vector<std::vector<std::string>> er;
  const json& zeta = at(j, "/closed_loop/damping_ratios", file);
  for (size_t k = 0; k < eig.size() && k < 8; ++k)
    er.push_back({fmt(eig[k].at(0).get<double>()), fmt(eig[k].at(1).get<double>()),
                  fmt(zeta.at(k).get<double>(), 3)});
  d.table({"Re λ [1/s]", "Im λ [rad/s]", "damping ζ"}, er);
  std::vector<std::vector<std::string>> rows;
  const json& loops = at(j, "/loops", file);
  for (size_t k = 0; k < loops.size(); ++k) {
    const std::string base = "/loops/" + std::to_string(k);
    const json& l = loops[k];
    rows.push_back(
        {l.at("name").get<std::string>() + " (" + l.at("break_at").get<std::string>() + ")",
         fmt(number(j, base + "/gain_margin_db", file), 3),
         fmt(number(j, base + "/phase_crossover_rad_s", file), 3),
         fmt(number(j, base + "/phase_margin_deg", file), 3),
         fmt(number(j, base + "/gain_crossover_rad_s", file), 3),
         fmt(number(j, base + "/delay_margin_s", file), 3),
         fmt(number(j, base + "/disk_margin_alpha", file), 3)});
  }
  d.table({"loop (break)", "GM [dB]", "at [rad/s]", "PM [deg]", "at [rad/s]", "delay margin [s]",
           "disk α"},
          rows);
  for (size_t k = 0; k < loops.size(); ++k) {
    const std::string base = "/loops/" + std::to_string(k);
    const std::string name = loops[k].at("name").get<std::string>();
    StateSpace L;
    L.A = matrix(at(j, base + "/loop_transfer/A", file), file, base + "/loop_transfer/A");
    L.B = matrix(at(j, base + "/loop_transfer/B", file), file, base + "/loop_transfer/B");
    L.C = matrix(at(j, base + "/loop_transfer/C", file), file, base + "/loop_transfer/C");
    L.D = matrix(at(j, base + "/loop_transfer/D", file), file, base + "/loop_transfer/D");
    if (j.contains("loops") && loops[k]["loop_transfer"].contains("sample_time_s"))
      L.sample_time_s = number(j, base + "/loop_transfer/sample_time_s", file);
    if (L.B.cols() != 1 || L.C.rows() != 1 || L.A.rows() != L.A.cols() ||
        L.B.rows() != L.A.rows() || L.C.cols() != L.A.rows() || L.D.rows() != 1 || L.D.cols() != 1)
      throw InputError(file + ": " + base +
                       "/loop_transfer: inconsistent sizes (expected A n x n, B n x 1, C 1 x n, "
                       "D 1 x 1)");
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
    const double wgc = number(j, base + "/gain_crossover_rad_s", file);
    const double wpc = number(j, base + "/phase_crossover_rad_s", file);
    if (std::isfinite(wgc)) {
      const Marker m{wgc, "PM " + fmt(number(j, base + "/phase_margin_deg", file), 3) + "°"};
      pm.markers.push_back(m);
      pp.markers.push_back(m);
    }
    if (std::isfinite(wpc)) {
      const Marker m{wpc, "GM " + fmt(number(j, base + "/gain_margin_db", file), 3) + " dB"};
      pm.markers.push_back(m);
      pp.markers.push_back(m);
    }
    d.figure(stem + "-bode-" + name, render_svg({pm, pp}, 900, 640),
             "Bode plot of the " + name + " loop broken at " +
                 loops[k].at("break_at").get<std::string>() + ", margins marked");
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
  d.heading(2, "Controller comparison");
  const json& results = at(j, "/results", file);
  d.paragraph(fmt(number(j, "/simulations", file)) + " simulations (" +
              std::to_string(at(j, "/plants", file).size()) + " plant(s) per scenario) in " +
              fmt(number(j, "/elapsed_s", file), 3) + " s on " + fmt(number(j, "/threads", file)) +
              " thread(s).");
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> entries, scenarios;
  std::map<std::pair<std::string, std::string>, double> itae;
  for (size_t k = 0; k < results.size(); ++k) {
    const std::string base = "/results/" + std::to_string(k);
    const std::string e = at(j, base + "/entry", file).get<std::string>();
    const std::string s = at(j, base + "/scenario", file).get<std::string>();
    if (std::find(entries.begin(), entries.end(), e) == entries.end()) entries.push_back(e);
    if (std::find(scenarios.begin(), scenarios.end(), s) == scenarios.end()) scenarios.push_back(s);
    itae[{e, s}] = number(j, base + "/itae/mean", file);
    rows.push_back({e, s, fmt(number(j, base + "/itae/mean", file)),
                    fmt(number(j, base + "/itae/worst", file)),
                    fmt(number(j, base + "/position_rms_m/mean", file), 3),
                    fmt(number(j, base + "/yaw_rms_rad/mean", file), 3),
                    fmt(number(j, base + "/effort_voltage/mean", file)),
                    fmt(100.0 * number(j, base + "/failure_rate", file), 3) + " %"});
  }
  d.table({"controller", "scenario", "ITAE mean [m s²]", "ITAE worst", "RMS mean [m]",
           "yaw RMS [rad]", "effort [V² s]", "failures"},
          rows);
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
