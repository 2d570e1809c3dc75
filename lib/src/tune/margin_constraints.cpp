#include "quadtune/tune/margin_constraints.hpp"

#include <algorithm>
#include <cmath>

namespace quadtune {
namespace {

struct MetricName {
  const char* name;
  MarginQuantity::Metric metric;
};
constexpr MetricName kMetrics[] = {{"gain_margin_db", MarginQuantity::Metric::kGainMarginDb},
                                   {"phase_margin_deg", MarginQuantity::Metric::kPhaseMarginDeg},
                                   {"delay_margin_s", MarginQuantity::Metric::kDelayMarginS},
                                   {"disk_margin_alpha", MarginQuantity::Metric::kDiskMarginAlpha}};

}  // namespace

bool parse_margin_quantity(const std::string& name, MarginQuantity* out) {
  if (name == "max_real_eigenvalue") {
    out->kind = MarginQuantity::Kind::kStability;
    return true;
  }
  const size_t dot = name.find('.');
  if (dot == std::string::npos) return false;
  const std::string loop = name.substr(0, dot), metric = name.substr(dot + 1);
  bool found = false;
  for (const MetricName& m : kMetrics)
    if (metric == m.name) out->metric = m.metric, found = true;
  if (!found) return false;
  if (loop == "multiloop") {
    out->kind = MarginQuantity::Kind::kMultiloop;
    return out->metric == MarginQuantity::Metric::kDiskMarginAlpha;
  }
  for (LoopPoint p : kEveryLoopPoint)
    if (loop == loop_name(p)) {
      out->kind = MarginQuantity::Kind::kLoop;
      out->loop = p;
      return true;
    }
  return false;
}

std::string margin_quantity_help() {
  return "LOOP.gain_margin_db, LOOP.phase_margin_deg, LOOP.delay_margin_s, "
         "LOOP.disk_margin_alpha (LOOP: z, roll, pitch, yaw, x, y; px4 also roll_rate, "
         "pitch_rate, yaw_rate, vx, vy, vz), "
         "multiloop.disk_margin_alpha, max_real_eigenvalue";
}

double margin_value(const LoopAnalysis& a, const MarginQuantity& q) {
  if (q.kind == MarginQuantity::Kind::kStability) return a.eigenvalues.front().real();
  if (q.kind == MarginQuantity::Kind::kMultiloop) return a.multiloop.alpha;
  const LoopMargins& m = a.loops[static_cast<int>(q.loop)].margins;
  double v = 0.0;
  switch (q.metric) {
    case MarginQuantity::Metric::kGainMarginDb:
      v = std::isfinite(m.gain_margin_db) ? std::abs(m.gain_margin_db) : 100.0;
      break;
    case MarginQuantity::Metric::kPhaseMarginDeg:
      v = std::isfinite(m.phase_margin_deg) ? m.phase_margin_deg : 180.0;
      break;
    case MarginQuantity::Metric::kDelayMarginS:
      v = std::isfinite(m.delay_margin_s) ? m.delay_margin_s : 100.0;
      break;
    case MarginQuantity::Metric::kDiskMarginAlpha:
      v = m.disk.alpha;
      break;
  }
  // A closed loop that is not asymptotically stable has no margin, whatever the crossings say.
  return a.stable ? v : std::min(v, 0.0);
}

}  // namespace quadtune
