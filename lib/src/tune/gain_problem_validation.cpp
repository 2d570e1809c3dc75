// The tuning problem's options checked at the edge (validate) and the constraint quantities.
#include "quadtune/tune/gain_problem.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <set>
#include <stdexcept>

#include "quadtune/linear/closed_loop_model.hpp"
#include "quadtune/tune/margin_constraints.hpp"

namespace quadtune {
namespace {

bool finite_nonnegative(double v) {
  return std::isfinite(v) && v >= 0.0;
}

}  // namespace

const std::vector<std::string>& constraint_quantities() {
  static const std::vector<std::string> names = {"max_tilt_deg", "saturation_fraction",
                                                 "final_position_error_m", "position_rms_m",
                                                 "yaw_rms_rad"};
  return names;
}

bool validate(const GainTuningOptions& o, std::string* why) {
  if (o.scenarios.empty()) return *why = "no scenario to tune on", false;
  double total = 0.0;
  for (const TuningScenario& s : o.scenarios) {
    if (s.scenario.kind != ScenarioKind::kQuadrotor)
      return *why = "scenario \"" + s.scenario.name +
                    "\" is a single-state example; tuning flies quadrotor scenarios",
             false;
    if (!finite_nonnegative(s.weight))
      return *why = "scenario \"" + s.scenario.name + "\": weight must be finite and >= 0", false;
    total += s.weight;
  }
  if (!(total > 0.0)) return *why = "the scenario weights sum to 0", false;
  const CostWeights& w = o.weights;
  for (double v : {w.position_itae, w.position_ise, w.position_iae, w.yaw_itae, w.yaw_ise,
                   w.yaw_iae, w.effort, w.saturation, w.max_tilt_deg})
    if (!finite_nonnegative(v)) return *why = "cost weights must be finite and >= 0", false;
  if (!(std::isfinite(w.failure_penalty) && w.failure_penalty > 0.0))
    return *why = "failure_penalty must be finite and > 0", false;
  NamedGains g = mission_gains(o.base);
  for (const GainBound& b : o.bounds) {
    if (!g.contains(b.name)) return *why = "bounds: no gain named \"" + b.name + "\"", false;
    if (!(std::isfinite(b.lower) && std::isfinite(b.upper) && b.lower <= b.upper))
      return *why = "bounds of \"" + b.name + "\": need finite lower <= upper", false;
  }
  std::set<std::string> seen;
  for (const std::string& f : o.free) {
    if (!g.contains(f)) return *why = "free: no gain named \"" + f + "\"", false;
    if (!seen.insert(f).second) return *why = "free: \"" + f + "\" is listed twice", false;
  }
  const GainProblem probe_bounds_only = [&] {
    GainTuningOptions copy = o;  // the bounds as the problem will apply them
    copy.scenarios.resize(1);
    copy.robust.samples = 0;
    copy.scaling = ScenarioScaling::kNone;
    return GainProblem(copy);
  }();
  const NamedGains start = probe_bounds_only.start_gains();
  for (const std::string& name : probe_bounds_only.free_names()) {
    const GainSpec& s = start.specs()[*start.index_of(name)];
    if (!(s.lower < s.upper))
      return *why = "gain \"" + name + "\": bounds [" + std::to_string(s.lower) + ", " +
                    std::to_string(s.upper) + "] leave the tuner no room",
             false;
    if (s.value < s.lower || s.value > s.upper)
      return *why = "gain \"" + name + "\": start " + std::to_string(s.value) +
                    " lies outside its bounds [" + std::to_string(s.lower) + ", " +
                    std::to_string(s.upper) + "]",
             false;
  }
  const RobustOptions& r = o.robust;
  if (r.samples < 0) return *why = "robust.samples must be >= 0", false;
  for (double v : {r.mass, r.inertia, r.drag, r.lift, r.rotor, r.weak_motor})
    if (!(std::isfinite(v) && v >= 0.0 && v < 1.0))
      return *why = "robust spreads and weak_motor must lie in [0, 1)", false;
  for (const ConstraintSpec& c : o.constraints) {
    const auto& q = constraint_quantities();
    MarginQuantity mq;
    const bool margin = parse_margin_quantity(c.name, &mq);
    if (std::find(q.begin(), q.end(), c.name) == q.end() && !margin)
      return *why = "constraint on unknown quantity \"" + c.name + "\"", false;
    if (margin && o.base.controller.drive.ideal_rotors)
      return *why = "constraint " + c.name + ": margins need the rotor dynamics (ideal_rotors off)",
             false;
    if (!std::isfinite(c.bound)) return *why = "constraint " + c.name + ": bound not finite", false;
    if (margin && mq.kind == MarginQuantity::Kind::kLoop) {
      const std::vector<LoopPoint> loops = law_loop_points(o.base.controller.kind);
      if (std::find(loops.begin(), loops.end(), mq.loop) == loops.end())
        return *why = "constraint " + c.name + ": the " +
                      std::string(law_name(o.base.controller.kind, ScenarioKind::kQuadrotor)) +
                      " law has no loop " + std::string(loop_name(mq.loop)),
               false;
    }
  }
  if (!(o.residual_interval_s >= o.base.simulation.dt_s))
    return *why = "residual_interval_s must be at least the integration step", false;
  return true;
}

}  // namespace quadtune
