#include "quadtune/io/tune_config.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "quadtune/io/config.hpp"
#include "quadtune/io/json_object.hpp"
#include "quadtune/tune/margin_constraints.hpp"

namespace quadtune {

// Cost weights and gain bounds are bounded so that J stays finite for any finite metrics.
constexpr double kMaxWeight = 1e6;
constexpr double kMaxGainBound = 1e6;

namespace {

std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t"), b = s.find_last_not_of(" \t");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

std::vector<std::string> string_list(JsonObject& obj, const std::string& key) {
  std::vector<std::string> out;
  const nlohmann::json* v = obj.get(key);
  if (!v) return out;
  if (!v->is_array()) obj.fail(key, "expected an array of strings, got " + describe(*v));
  for (size_t i = 0; i < v->size(); ++i) {
    if (!(*v)[i].is_string())
      throw_input_error(obj.file(), obj.path_of(key) + "/" + std::to_string(i),
                        "expected a string, got " + describe((*v)[i]));
    if ((*v)[i].get<std::string>().empty())
      throw_input_error(obj.file(), obj.path_of(key) + "/" + std::to_string(i),
                        "expected a non-empty string");
    out.push_back((*v)[i].get<std::string>());
  }
  return out;
}

double fraction(JsonObject& obj, const std::string& key, double fallback) {
  const double v = obj.non_negative(key, fallback);
  if (v >= 1.0) obj.fail(key, "expected a fraction in [0, 1), got " + std::to_string(v));
  return v;
}

}  // namespace

bool parse_constraint(const std::string& text, ConstraintSpec* out, std::string* why) {
  size_t at = text.find("<=");
  bool at_most = true;
  if (at == std::string::npos) {
    at = text.find(">=");
    at_most = false;
  }
  if (at == std::string::npos) {
    *why = "constraint \"" + text + "\": expected NAME<=BOUND or NAME>=BOUND";
    return false;
  }
  const std::string name = trim(text.substr(0, at)), bound = trim(text.substr(at + 2));
  const auto& q = constraint_quantities();
  MarginQuantity margin;
  if (std::find(q.begin(), q.end(), name) == q.end() && !parse_margin_quantity(name, &margin)) {
    std::string list;
    for (const std::string& n : q) list += (list.empty() ? "" : ", ") + n;
    *why = "constraint " + quoted_input(text) + ": unknown quantity " + quoted_input(name) +
           " (expected " + list + ", " + margin_quantity_help() + ")";
    return false;
  }
  char* end = nullptr;
  const double b = std::strtod(bound.c_str(), &end);
  if (bound.empty() || *end != '\0' || !std::isfinite(b)) {
    *why = "constraint \"" + text + "\": bound \"" + bound + "\" is not a finite number";
    return false;
  }
  *out = {name, b, at_most};
  return true;
}

std::string constraint_text(const ConstraintSpec& c) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", c.bound);
  return c.name + (c.at_most ? "<=" : ">=") + buf;
}

void parse_tuning(const nlohmann::json& tuning, const std::string& file, const std::string& path,
                  TuningSettings* s) {
  JsonObject t(tuning, file, path);
  GainTuningOptions& p = s->problem;
  OptimizerOptions& o = s->optimizer;
  if (auto name = t.string("optimizer")) {
    std::string why;
    if (!parse_optimizer(*name, &o, &why)) t.fail("optimizer", why);
    s->optimizer_given = true;
  }
  o.max_evaluations = t.positive_integer("max_evals", o.max_evaluations);
  if (o.max_evaluations > 10000000) t.fail("max_evals", "expected at most 10000000 evaluations");
  o.max_time_s = t.non_negative("max_time_s", o.max_time_s);
  o.relative_tolerance = t.positive("tolerance", o.relative_tolerance);
  if (const nlohmann::json* seed = t.get("seed")) {
    if (!seed->is_number_unsigned())
      t.fail("seed", "expected an integer >= 0, got " + describe(*seed));
    o.seed = seed->get<unsigned long>();
    p.robust.seed = o.seed;
  }
  if (t.has("free")) {
    p.free = string_list(t, "free");
    if (p.free.empty())
      t.fail("free", "expected at least one gain name (omit it to free them all)");
    for (size_t i = 0; i < p.free.size(); ++i)
      if (p.free[i].empty())
        throw_input_error(file, t.path_of("free") + "/" + std::to_string(i), "an empty gain name");
  }
  if (auto b = t.object("bounds")) {
    const nlohmann::json& raw = *t.get("bounds");
    for (auto it = raw.begin(); it != raw.end(); ++it) {
      const auto pair = b->numbers(it.key(), 2);
      if ((*pair)[0] > (*pair)[1]) b->fail(it.key(), "lower bound above upper bound");
      // Gains are non-negative; 1e6 is far above every law's default range (at most 1e4).
      if (!((*pair)[0] >= 0.0 && (*pair)[1] <= kMaxGainBound))
        b->fail(it.key(), "expected bounds within [0, 1e6]");
      p.bounds.push_back({it.key(), (*pair)[0], (*pair)[1]});
    }
    b->finish();
  }
  if (auto w = t.object("weights")) {
    CostWeights& c = p.weights;
    c.position_itae = w->non_negative("position_itae", c.position_itae);
    c.position_ise = w->non_negative("position_ise", c.position_ise);
    c.position_iae = w->non_negative("position_iae", c.position_iae);
    c.yaw_itae = w->non_negative("yaw_itae", c.yaw_itae);
    c.yaw_ise = w->non_negative("yaw_ise", c.yaw_ise);
    c.yaw_iae = w->non_negative("yaw_iae", c.yaw_iae);
    c.effort = w->non_negative("effort", c.effort);
    c.saturation = w->non_negative("saturation", c.saturation);
    c.max_tilt_deg = w->non_negative("max_tilt_deg", c.max_tilt_deg);
    c.command_jitter = w->non_negative("command_jitter", c.command_jitter);
    c.failure_penalty = w->positive("failure_penalty", c.failure_penalty);
    for (const char* key :
         {"position_itae", "position_ise", "position_iae", "yaw_itae", "yaw_ise", "yaw_iae",
          "effort", "saturation", "max_tilt_deg", "command_jitter", "failure_penalty"})
      if (w->has(key) && !(w->peek(key)->get<double>() <= kMaxWeight))
        w->fail(key, "expected a weight of at most 1e6");
    if (!(c.position_itae + c.position_ise + c.position_iae + c.yaw_itae + c.yaw_ise + c.yaw_iae +
              c.effort + c.saturation + c.max_tilt_deg >
          0.0))
      throw_input_error(file, w->path(),
                        "every cost weight is 0: the cost would not depend on the gains");
    w->finish();
  }
  if (auto sw = t.object("scenario_weights")) {
    const nlohmann::json& raw = *t.get("scenario_weights");
    for (auto it = raw.begin(); it != raw.end(); ++it) {
      auto match =
          std::find_if(p.scenarios.begin(), p.scenarios.end(),
                       [&](const TuningScenario& ts) { return ts.scenario.name == it.key(); });
      if (match == p.scenarios.end()) sw->fail(it.key(), "no scenario of this name is tuned on");
      match->weight = sw->non_negative(it.key(), 1.0);
      if (!(match->weight <= kMaxWeight)) sw->fail(it.key(), "expected a weight of at most 1e6");
    }
    double total = 0.0;
    for (const TuningScenario& ts : p.scenarios) total += ts.weight;
    if (!(total > 0.0))
      throw_input_error(file, sw->path(), "every scenario weight is 0: nothing would be tuned");
    sw->finish();
  }
  if (auto r = t.object("robust")) {
    RobustOptions& ro = p.robust;
    if (const nlohmann::json* n = r->get("samples")) {
      if (!n->is_number_integer() || n->get<long>() < 0 || n->get<long>() > 100000)
        r->fail("samples", "expected an integer in [0, 100000], got " + describe(*n));
      ro.samples = n->get<int>();
    }
    ro.mass = fraction(*r, "mass", ro.mass);
    ro.inertia = fraction(*r, "inertia", ro.inertia);
    ro.drag = fraction(*r, "drag", ro.drag);
    ro.lift = fraction(*r, "lift", ro.lift);
    ro.rotor = fraction(*r, "rotor", ro.rotor);
    ro.weak_motor = fraction(*r, "weak_motor", ro.weak_motor);
    if (auto a = r->string("aggregate")) {
      if (*a == "mean")
        ro.aggregate = RobustAggregate::kMean;
      else if (*a == "worst")
        ro.aggregate = RobustAggregate::kWorst;
      else
        r->fail("aggregate", "expected \"mean\" or \"worst\", got " + quoted_input(*a));
    }
    r->finish();
  }
  if (t.has("constraints")) {
    const std::vector<std::string> list = string_list(t, "constraints");
    for (size_t i = 0; i < list.size(); ++i) {
      ConstraintSpec c;
      std::string why;
      if (!parse_constraint(list[i], &c, &why))
        throw_input_error(file, t.path_of("constraints") + "/" + std::to_string(i), why);
      p.constraints.push_back(c);
    }
  }
  if (auto l = t.string("limits")) {
    if (*l != "default" && *l != "none")
      t.fail("limits", "expected \"default\" or \"none\", got \"" + *l + "\"");
    s->default_limits = *l == "default";
  }
  if (auto a = t.string("aggregate")) {
    if (*a != "mean" && *a != "worst")
      t.fail("aggregate", "expected \"mean\" or \"worst\", got " + quoted_input(*a));
    p.scenario_aggregate = *a == "mean" ? RobustAggregate::kMean : RobustAggregate::kWorst;
  }
  if (auto n = t.string("normalize")) {
    if (*n == "auto")
      p.scaling = ScenarioScaling::kAuto;
    else if (*n == "start")
      p.scaling = ScenarioScaling::kStart;
    else if (*n == "none")
      p.scaling = ScenarioScaling::kNone;
    else
      t.fail("normalize", "expected \"auto\", \"start\" or \"none\", got \"" + *n + "\"");
  }
  if (const nlohmann::json* v = t.get("validate")) {
    if (!v->is_array()) t.fail("validate", "expected an array of scenarios, got " + describe(*v));
    s->validation.clear();
    s->validation_given = true;
    for (size_t i = 0; i < v->size(); ++i) {
      const std::string at = t.path_of("validate") + "/" + std::to_string(i);
      Scenario sc = parse_scenario((*v)[i], file, at);
      if (sc.kind != ScenarioKind::kQuadrotor)
        throw_input_error(
            file, at, "\"" + sc.name + "\" is a single-state example, not a quadrotor scenario");
      s->validation.push_back(std::move(sc));
    }
  }
  p.residual_interval_s = t.positive("residual_interval_s", p.residual_interval_s);
  t.finish();
}

}  // namespace quadtune
