#include "quadtune/io/report_readers.hpp"
#include "quadtune/io/files.hpp"

#include <algorithm>

#include <fstream>

#include <filesystem>

#include <cmath>
#include <sstream>

#include "quadtune/io/input_error.hpp"

namespace quadtune {
namespace {

using json = nlohmann::ordered_json;

// Typed reads at JSON pointers under a base path; every error is "file: path: what".
class Reader {
 public:
  Reader(const json& root, std::string file) : root_(root), file_(std::move(file)) {}

  const json& at(const std::string& p) const {
    try {
      return root_.at(json::json_pointer(p));
    } catch (const json::exception&) {
      fail(p, "missing");
    }
  }
  bool has(const std::string& p) const { return root_.contains(json::json_pointer(p)); }
  // A number; null (an infinite margin, a frequency that does not exist) reads as NaN.
  double number(const std::string& p) const {
    const json& v = at(p);
    if (v.is_null()) return std::nan("");
    if (!v.is_number()) fail(p, "expected a number");
    return v.get<double>();
  }
  // A number that a report may leave out (NaN then), as number() otherwise.
  double optional_number(const std::string& p) const { return has(p) ? number(p) : std::nan(""); }
  bool boolean(const std::string& p) const {
    const json& v = at(p);
    if (!v.is_boolean()) fail(p, "expected true or false");
    return v.get<bool>();
  }
  std::string text(const std::string& p) const {
    const json& v = at(p);
    if (!v.is_string()) fail(p, "expected a string");
    return v.get<std::string>();
  }
  // A whole number in [0, 1e12] (a count).
  size_t count(const std::string& p) const {
    const json& v = at(p);
    if (!v.is_number_unsigned() || v.get<double>() > 1e12) fail(p, "expected a count");
    return v.get<size_t>();
  }
  size_t array(const std::string& p) const {
    const json& v = at(p);
    if (!v.is_array()) fail(p, "expected an array");
    return v.size();
  }
  const json& object(const std::string& p) const {
    const json& v = at(p);
    if (!v.is_object()) fail(p, "expected an object");
    return v;
  }
  Eigen::MatrixXd matrix(const std::string& p) const {
    const size_t r = array(p);
    const size_t c = r > 0 ? array(p + "/0") : 0;
    Eigen::MatrixXd m(static_cast<int>(r), static_cast<int>(c));
    for (size_t i = 0; i < r; ++i) {
      const std::string row = p + "/" + std::to_string(i);
      if (array(row) != c) fail(row, "ragged matrix (expected " + std::to_string(c) + " columns)");
      for (size_t k = 0; k < c; ++k) {
        // null: a NaN the writer could not put in JSON (a diverged linearization); the
        // caller decides what a non-finite model can still show.
        m(static_cast<int>(i), static_cast<int>(k)) = number(row + "/" + std::to_string(k));
      }
    }
    return m;
  }
  [[noreturn]] void fail(const std::string& p, const std::string& what) const {
    throw InputError(file_ + ": " + (p.empty() ? "/" : p) + ": " + what);
  }
  const std::string& file() const { return file_; }

 private:
  const json& root_;
  std::string file_;
};

std::string item(const std::string& p, size_t k) {
  return p + "/" + std::to_string(k);
}

// A "metrics" object as the sim report writes it (metrics_to_json, or the tracking form).
FlightMetricsView flight_metrics(const Reader& r, const std::string& p) {
  FlightMetricsView m;
  m.quadrotor = r.has(p + "/position");
  if (m.quadrotor) {
    m.position_itae = r.number(p + "/position/itae");
    m.position_rms_m = r.number(p + "/position/rms");
    m.final_position_error_m = r.number(p + "/final_position_error_m");
    m.yaw_rms_rad = r.number(p + "/yaw/rms");
    m.max_tilt_deg = r.number(p + "/max_tilt_deg");
    m.saturation_fraction = r.number(p + "/saturation_fraction");
  } else {
    m.tracking_rms = r.number(p + "/tracking/rms");
    m.final_tracking_error = r.number(p + "/final_tracking_error");
  }
  return m;
}

// {"failed", "failure_time_s", "metrics"}.
FlightView flight(const Reader& r, const std::string& p) {
  FlightView f;
  f.failed = r.boolean(p + "/failed");
  f.failure_time_s = r.number(p + "/failure_time_s");
  f.metrics = flight_metrics(r, p + "/metrics");
  return f;
}

LoopMarginsView loop_margins_view(const Reader& r, const std::string& p) {
  LoopMarginsView l;
  l.name = r.text(p + "/name");
  l.break_at = r.has(p + "/break_at") ? r.text(p + "/break_at") : "";
  l.gain_margin_db = r.number(p + "/gain_margin_db");
  l.phase_margin_deg = r.number(p + "/phase_margin_deg");
  l.phase_crossover_rad_s = r.optional_number(p + "/phase_crossover_rad_s");
  l.gain_crossover_rad_s = r.optional_number(p + "/gain_crossover_rad_s");
  l.delay_margin_s = r.optional_number(p + "/delay_margin_s");
  l.disk_margin_alpha = r.optional_number(p + "/disk_margin_alpha");
  return l;
}

std::optional<MarginsView> margins_view(const Reader& r, const std::string& p) {
  if (!r.has(p) || r.at(p).is_null()) return std::nullopt;
  MarginsView m;
  m.stable = r.boolean(p + "/stable");
  const size_t n = r.array(p + "/loops");
  for (size_t k = 0; k < n; ++k) m.loops.push_back(loop_margins_view(r, item(p + "/loops", k)));
  return m;
}

std::vector<std::pair<std::string, double>> gains_view(const Reader& r, const std::string& p) {
  std::vector<std::pair<std::string, double>> out;
  for (auto it = r.object(p).begin(); it != r.object(p).end(); ++it)
    out.emplace_back(it.key(), r.number(p + "/" + it.key()));
  return out;
}

}  // namespace

SimReportView read_sim_report(const json& j, const std::string& file) {
  const Reader r(j, file);
  SimReportView v;
  v.law = r.text("/law");
  v.scenario = r.text("/scenario");
  v.flight = flight(r, "");
  if (r.has("/estimates"))
    for (auto it = r.object("/estimates").begin(); it != r.object("/estimates").end(); ++it) {
      const std::string p = "/estimates/" + it.key();
      v.estimates.push_back({it.key(), r.number(p + "/final"), r.number(p + "/true")});
    }
  return v;
}

TuneReportView read_tune_report(const json& j, const std::string& file) {
  const Reader r(j, file);
  TuneReportView v;
  v.law = r.text("/law");
  const size_t ns = r.array("/scenarios");
  for (size_t k = 0; k < ns; ++k) v.scenarios.push_back(r.text(item("/scenarios", k) + "/name"));
  v.optimizer = r.text("/optimizer");
  v.evaluations = r.number("/evaluations");
  v.elapsed_s = r.number("/elapsed_s");
  v.threads = r.number("/threads");
  v.termination_reason = r.text("/termination/reason");
  v.initial_cost = r.number("/initial/cost");
  v.best_cost = r.number("/best/cost");
  v.initial_gains = gains_view(r, "/initial/gains");
  v.best_gains = gains_view(r, "/best/gains");
  if (v.best_gains.size() != v.initial_gains.size())
    r.fail("/best/gains", "expected the same gains as /initial/gains");
  for (size_t k = 0; k < v.initial_gains.size(); ++k)
    if (v.best_gains[k].first != v.initial_gains[k].first)
      r.fail("/best/gains/" + v.initial_gains[k].first, "missing");
  const size_t nh = r.array("/history");
  for (size_t k = 0; k < nh; ++k) {
    const std::string p = item("/history", k);
    if (r.array(p) != 3) r.fail(p, "expected [evaluation, cost, best so far]");
    v.history.push_back({r.number(p + "/0"), r.number(p + "/1"), r.number(p + "/2")});
  }
  for (auto it = r.object("/initial/metrics").begin(); it != r.object("/initial/metrics").end();
       ++it)
    v.flights.push_back({it.key(), flight(r, "/initial/metrics/" + it.key()),
                         flight(r, "/best/metrics/" + it.key())});
  if (r.has("/constraints")) {
    const size_t nc = r.array("/constraints");
    for (size_t k = 0; k < nc; ++k) {
      const std::string p = item("/constraints", k);
      v.constraints.push_back({r.text(p + "/name"), r.text(p + "/sense"), r.number(p + "/bound"),
                               r.number(p + "/value"), r.boolean(p + "/met")});
    }
  }
  v.initial_margins = margins_view(r, "/initial/margins");
  v.best_margins = margins_view(r, "/best/margins");
  if (r.has("/validation")) {
    const size_t nv = r.array("/validation");
    for (size_t k = 0; k < nv; ++k) {
      const std::string p = item("/validation", k);
      TuneReportView::Validation s;
      s.scenario = r.text(p + "/scenario");
      const size_t np = r.array(p + "/plants");
      for (size_t q = 0; q < np; ++q) {
        const std::string pp = item(p + "/plants", q);
        s.plants.push_back({flight(r, pp + "/initial"), flight(r, pp + "/best"),
                            r.boolean(pp + "/regressed"), r.text(pp + "/why")});
      }
      v.validation.push_back(std::move(s));
    }
    v.regressed = r.boolean("/regressed");
  }
  return v;
}

LinearizeReportView read_linearize_report(const json& j, const std::string& file) {
  const Reader r(j, file);
  LinearizeReportView v;
  v.law = r.text("/law");
  v.stable = r.boolean("/closed_loop/stable");
  const size_t ne = r.array("/closed_loop/eigenvalues");
  if (r.array("/closed_loop/damping_ratios") != ne)
    r.fail("/closed_loop/damping_ratios", "expected one per eigenvalue");
  for (size_t k = 0; k < ne; ++k) {
    const std::string p = item("/closed_loop/eigenvalues", k);
    if (r.array(p) != 2) r.fail(p, "expected [re, im]");
    v.eigenvalues.emplace_back(r.number(p + "/0"), r.number(p + "/1"));
    v.damping_ratios.push_back(r.number(item("/closed_loop/damping_ratios", k)));
  }
  const size_t nl = r.array("/loops");
  if (nl > 64) r.fail("/loops", "expected at most 64 loops, got " + std::to_string(nl));
  for (size_t k = 0; k < nl; ++k) {
    const std::string p = item("/loops", k);
    LinearizeReportView::Loop l;
    l.margins = loop_margins_view(r, p);
    StateSpace& L = l.loop_transfer;
    const std::string t = p + "/loop_transfer";
    L.A = r.matrix(t + "/A");
    L.B = r.matrix(t + "/B");
    L.C = r.matrix(t + "/C");
    L.D = r.matrix(t + "/D");
    if (r.has(t + "/sample_time_s")) L.sample_time_s = r.number(t + "/sample_time_s");
    if (!(L.sample_time_s >= 0.0)) r.fail(t + "/sample_time_s", "expected a number >= 0");
    const long n = L.A.rows();
    if (L.A.cols() != n || L.B.rows() != n || L.B.cols() != 1 || L.C.rows() != 1 ||
        L.C.cols() != n || L.D.rows() != 1 || L.D.cols() != 1)
      r.fail(t, "inconsistent sizes (expected A n x n, B n x 1, C 1 x n, D 1 x 1)");
    if (n > kMaxLoopStates)
      r.fail(t + "/A", "a loop transfer of " + std::to_string(n) + " states; at most " +
                           std::to_string(kMaxLoopStates) + " are analysed");
    v.loops.push_back(std::move(l));
  }
  return v;
}

ComparisonReportView read_comparison_report(const json& j, const std::string& file) {
  const Reader r(j, file);
  ComparisonReportView v;
  v.simulations = r.number("/simulations");
  v.plants = r.count("/plants");
  v.elapsed_s = r.number("/elapsed_s");
  v.threads = r.number("/threads");
  const size_t n = r.array("/results");
  for (size_t k = 0; k < n; ++k) {
    const std::string p = item("/results", k);
    ComparisonReportView::Cell c;
    c.entry = r.text(p + "/entry");
    c.scenario = r.text(p + "/scenario");
    c.itae_mean = r.number(p + "/itae/mean");
    c.itae_worst = r.number(p + "/itae/worst");
    c.itae_p50 = r.number(p + "/itae/p50");
    c.itae_p95 = r.number(p + "/itae/p95");
    c.itae_p99 = r.number(p + "/itae/p99");
    c.position_rms_mean = r.number(p + "/position_rms_m/mean");
    c.position_rms_p95 = r.number(p + "/position_rms_m/p95");
    c.yaw_rms_mean = r.number(p + "/yaw_rms_rad/mean");
    c.effort_mean = r.number(p + "/effort_voltage/mean");
    c.failure_rate = r.number(p + "/failure_rate");
    v.results.push_back(c);
  }
  return v;
}

}  // namespace quadtune
