#include "quadtune/tune/default_tuning.hpp"

#include "quadtune/linear/loop_analysis.hpp"
#include "quadtune/reference/scenario.hpp"

namespace quadtune {

std::vector<std::string> default_training_scenarios() {
  return {"aerodrome", "helix", "adaptive-yaw"};
}

std::vector<std::string> default_validation_scenarios(const std::vector<std::string>& trained) {
  std::vector<std::string> out;
  for (const std::string& name : builtin_scenario_names()) {
    if (builtin_scenario(name)->kind != ScenarioKind::kQuadrotor) continue;
    bool seen = false;
    for (const std::string& t : trained) seen |= t == name;
    if (!seen) out.push_back(name);
  }
  return out;
}

std::vector<ConstraintSpec> default_limits(double tilt_limit_deg) {
  std::vector<ConstraintSpec> out = {{"max_tilt_deg", tilt_limit_deg, true}};
  for (LoopPoint p : kAllLoopPoints) {
    const std::string loop = std::string(loop_name(p));
    out.push_back({loop + ".phase_margin_deg", kDefaultPhaseMarginDeg, false});
    out.push_back({loop + ".gain_margin_db", kDefaultGainMarginDb, false});
  }
  return out;
}

double tilt_limit_of(const NamedGains& g, std::string_view tilt_limit_gain) {
  if (tilt_limit_gain.empty() || !g.contains(tilt_limit_gain)) return kDefaultTiltLimitDeg;
  return g.get(tilt_limit_gain);
}

std::vector<ConstraintSpec> merge_constraints(const std::vector<ConstraintSpec>& limits,
                                              const std::vector<ConstraintSpec>& user) {
  std::vector<ConstraintSpec> out;
  for (const ConstraintSpec& l : limits) {
    bool replaced = false;
    for (const ConstraintSpec& u : user) replaced |= u.name == l.name && u.at_most == l.at_most;
    if (!replaced) out.push_back(l);
  }
  out.insert(out.end(), user.begin(), user.end());
  return out;
}

}  // namespace quadtune
