#include "quadtune/io/config.hpp"

#include <cmath>
#include <cstdio>

#include "quadtune/model/vehicle_fields.hpp"

namespace quadtune {
namespace {

std::string join_names(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

ControllerConfig parse_controller(const nlohmann::json& value, const std::string& file,
                                  ControllerConfig base) {
  const std::string path = "/controller";
  auto kind_of = [&](const std::string& name, const std::string& at) {
    if (!parse_controller_name(name, &base.kind))
      throw_input_error(file, at,
                        "unknown controller " + quoted_input(name) + " (expected " +
                            controller_names_help() + ")");
  };
  if (value.is_string()) {
    kind_of(value.get<std::string>(), path);
    return base;
  }
  JsonObject c(value, file, path);
  if (auto t = c.string("type")) kind_of(*t, c.path_of("type"));
  base.pid.max_tilt_deg = c.positive("max_tilt_deg", base.pid.max_tilt_deg);
  if (base.pid.max_tilt_deg >= 89.0) c.fail("max_tilt_deg", "expected a tilt limit below 89 deg");
  if (auto ff = c.string("gravity_feedforward")) {
    if (*ff == "none")
      base.pid.feedforward = GravityFeedforward::kNone;
    else if (*ff == "constant")
      base.pid.feedforward = GravityFeedforward::kConstant;
    else if (*ff == "tilt_compensated")
      base.pid.feedforward = GravityFeedforward::kTiltCompensated;
    else
      c.fail("gravity_feedforward",
             "expected none, constant or tilt_compensated, got " + quoted_input(*ff));
  }
  if (auto a = c.string("allocation")) {
    if (*a == "prioritized")
      base.drive.allocation = AllocationMode::kPrioritized;
    else if (*a == "naive")
      base.drive.allocation = AllocationMode::kNaiveClamp;
    else
      c.fail("allocation", "expected prioritized or naive, got " + quoted_input(*a));
  }
  base.drive.speed_gain_per_s = c.positive("rotor_speed_gain_per_s", base.drive.speed_gain_per_s);
  base.drive.ideal_rotors = c.boolean("ideal_rotors", base.drive.ideal_rotors);
  // Backstepping and adaptive backstepping: reference pre-filter and attitude command filter.
  BacksteppingOptions& b = base.backstepping;
  b.max_tilt_deg = base.pid.max_tilt_deg;
  b.reference_bandwidth_rad_s =
      c.positive("reference_bandwidth_rad_s", b.reference_bandwidth_rad_s);
  b.attitude_filter_bandwidth_rad_s =
      c.positive("attitude_filter_bandwidth_rad_s", b.attitude_filter_bandwidth_rad_s);
  c.finish();
  return base;
}

SimulationOptions parse_simulation(JsonObject& s, SimulationOptions o) {
  o.dt_s = s.positive("dt_s", o.dt_s);
  if (o.dt_s > 0.1 || o.dt_s < kMinStepS)
    s.fail("dt_s", "expected a step in [1e-5, 0.1] s, got " + describe(*s.get("dt_s")));
  o.controller_period_steps =
      s.positive_integer("controller_period_steps", o.controller_period_steps);
  if (auto i = s.string("integrator")) {
    if (*i == "rk4")
      o.integrator = Integrator::kRk4;
    else if (*i == "dormand_prince")
      o.integrator = Integrator::kDormandPrince;
    else
      s.fail("integrator", "expected rk4 or dormand_prince, got " + quoted_input(*i));
  }
  o.oracle_relative_tolerance =
      s.positive("oracle_relative_tolerance", o.oracle_relative_tolerance);
  o.max_position_error_m = s.positive("max_position_error_m", o.max_position_error_m);
  o.max_attitude_deg = s.positive("max_attitude_deg", o.max_attitude_deg);
  if (o.max_attitude_deg > 89.0) s.fail("max_attitude_deg", "expected at most 89 deg (SPEC §1)");
  if (const nlohmann::json* v = s.get("log_every_steps")) {
    if (!v->is_number_unsigned() || v->get<unsigned long long>() > 100000000ULL)
      s.fail("log_every_steps", "expected an integer in [0, 1e8], got " + describe(*v));
    o.log_every_steps = static_cast<int>(v->get<long long>());
  }
  s.finish();
  return o;
}

MassProfile parse_mass_profile(JsonObject& m, double nominal) {
  const std::string kind = m.string("profile", "constant");
  const double m0 = m.positive("initial_kg", nominal);
  MassProfile p = MassProfile::constant(m0);
  if (kind == "ramp") {
    const double m1 = m.positive("final_kg", m0);
    const double t0 = m.non_negative("start_s", 0.0), t1 = m.positive("end_s", 50.0);
    if (!(t1 > t0)) m.fail("end_s", "expected end_s > start_s");
    p = MassProfile::ramp(m0, m1, t0, t1);
  } else if (kind == "step") {
    p = MassProfile::step(m0, m.positive("final_kg", m0), m.non_negative("time_s", 0.0));
  } else if (kind != "constant") {
    m.fail("profile", "expected constant, ramp or step, got " + quoted_input(kind));
  }
  m.finish();
  return p;
}

void parse_initial(JsonObject& o, InitialCondition& ic) {
  auto vec3 = [&](const char* key, Eigen::Vector3d& out) {
    if (auto v = o.numbers(key, 3)) out = Eigen::Vector3d((*v)[0], (*v)[1], (*v)[2]);
  };
  vec3("position", ic.position);
  vec3("velocity", ic.velocity);
  vec3("attitude_rad", ic.attitude);
  vec3("body_rates_rad_s", ic.body_rates);
  if (o.has("rotor_speed_rad_s")) ic.rotor_speed_rad_s = o.non_negative("rotor_speed_rad_s", 0.0);
  if (std::abs(ic.attitude[0]) >= 1.55 || std::abs(ic.attitude[1]) >= 1.55)
    o.fail("attitude_rad", "expected |roll| and |pitch| below 89 deg (1.55 rad)");
  o.finish();
}

}  // namespace

Config default_config() {
  Config c;
  c.mission.scenario = *builtin_scenario("aerodrome");
  c.scenarios = {c.mission.scenario};
  return c;
}

// A reference's numbers are bounded so that every sample, rate and acceleration is finite
// (|a|·ω² and |slope|·duration_s stay far inside the doubles): far beyond any mission.
constexpr double kMaxReferenceValue = 1e9;      // [m], [rad], [m/s], [s]
constexpr double kMaxReferenceFrequency = 1e5;  // [rad/s], beyond the 1e-5 s step's Nyquist

Signal parse_signal(const nlohmann::json& value, const std::string& file, const std::string& path) {
  if (value.is_number()) {
    if (!(std::abs(value.get<double>()) <= kMaxReferenceValue))
      throw_input_error(file, path,
                        "expected a reference of at most 1e9 in magnitude, got " + describe(value));
    return Signal::constant(value.get<double>());
  }
  JsonObject s(value, file, path);
  for (const char* key : {"value", "slope", "offset", "amplitude", "phase_rad", "period_s",
                          "delay_s", "frequency_rad_s"})
    if (const nlohmann::json* v = s.peek(key); v && v->is_number()) {
      const double limit =
          std::string(key) == "frequency_rad_s" ? kMaxReferenceFrequency : kMaxReferenceValue;
      if (!(std::abs(v->get<double>()) <= limit))
        s.fail(key, std::string("expected at most ") +
                        (limit == kMaxReferenceValue ? "1e9" : "1e5") + " in magnitude, got " +
                        describe(*v));
    }
  if (const auto vals = s.peek("values"); vals && vals->is_array())
    for (size_t k = 0; k < vals->size(); ++k)
      if ((*vals)[k].is_number() && !(std::abs((*vals)[k].get<double>()) <= kMaxReferenceValue))
        throw_input_error(file, s.path_of("values") + "/" + std::to_string(k),
                          "expected at most 1e9 in magnitude, got " + describe((*vals)[k]));
  const auto type = s.string("type");
  if (!type) s.fail("type", "missing: expected constant, ramp, sine, piecewise or pulse");
  Signal out;
  if (*type == "constant") {
    out = Signal::constant(s.number("value", 0.0));
  } else if (*type == "ramp") {
    out = Signal::ramp(s.number("slope", 0.0), s.number("offset", 0.0));
  } else if (*type == "sine") {
    out = Signal::sine(s.number("amplitude", 1.0), s.non_negative("frequency_rad_s", 1.0),
                       s.number("phase_rad", 0.0), s.number("offset", 0.0));
  } else if (*type == "piecewise") {
    const auto times = s.numbers("times_s").value_or(std::vector<double>{});
    const auto values = s.numbers("values");
    if (!values || values->size() != times.size() + 1)
      s.fail("values",
             "expected one more value than times_s (" + std::to_string(times.size() + 1) + ")");
    for (size_t k = 1; k < times.size(); ++k)
      if (!(times[k] > times[k - 1]))
        throw_input_error(file, s.path_of("times_s") + "/" + std::to_string(k),
                          "expected increasing switching times");
    out = Signal::piecewise(times, *values);
  } else if (*type == "pulse") {
    const double period = s.positive("period_s", 1.0);
    const double width = s.positive("width_fraction", 0.5);
    if (width >= 1.0) s.fail("width_fraction", "expected a fraction in (0, 1)");
    out = Signal::pulse(s.number("amplitude", 1.0), period, width, s.non_negative("delay_s", 0.0));
  } else {
    s.fail("type", "unknown signal " + quoted_input(*type) +
                       " (expected constant, ramp, sine, piecewise or pulse)");
  }
  s.finish();
  return out;
}

Scenario parse_scenario(const nlohmann::json& value, const std::string& file,
                        const std::string& path) {
  if (value.is_string()) {
    const std::string name = value.get<std::string>();
    if (auto s = builtin_scenario(name)) return *s;
    throw_input_error(file, path,
                      "unknown scenario " + quoted_input(name) +
                          " (built in: " + join_names(builtin_scenario_names()) + ")");
  }
  JsonObject o(value, file, path);
  Scenario s;
  if (auto base = o.string("base")) {
    auto b = builtin_scenario(*base);
    if (!b) o.fail("base", "unknown scenario " + quoted_input(*base));
    s = *b;
  }
  s.name = o.string("name", s.name.empty() ? "custom" : s.name);
  s.description = o.string("description", s.description);
  s.duration_s = o.positive("duration_s", s.duration_s);
  if (s.duration_s > 1e5) o.fail("duration_s", "expected at most 1e5 s");
  if (auto r = o.object("reference")) {
    for (const char* axis : {"x", "y", "z", "psi", "phi", "theta"}) {
      const nlohmann::json* v = r->get(axis);
      if (!v) continue;
      Signal sig = parse_signal(*v, file, r->path_of(axis));
      const std::string a = axis;
      if (a == "x") s.reference.x = sig;
      if (a == "y") s.reference.y = sig;
      if (a == "z") s.reference.z = sig;
      if (a == "psi") s.reference.psi = sig;
      if (a == "phi") s.reference.phi = sig;
      if (a == "theta") s.reference.theta = sig;
      if (a == "phi" || a == "theta") s.reference.attitude_mode = true;
    }
    if (s.reference.attitude_mode && (r->has("x") || r->has("y")))
      r->fail("phi", "give either x/y or phi/theta references, not both");
    r->finish();
  }
  // Every reference, the base scenario's too, within the step bound at this duration.
  const std::pair<const char*, const Signal*> axes[] = {
      {"x", &s.reference.x},     {"y", &s.reference.y},     {"z", &s.reference.z},
      {"psi", &s.reference.psi}, {"phi", &s.reference.phi}, {"theta", &s.reference.theta}};
  for (const auto& [axis, sig] : axes) {
    if (const double n = sig->step_count(s.duration_s); n > double(kMaxReferenceSteps)) {
      char why[200];
      std::snprintf(why, sizeof why,
                    "%.3g steps in %g s: at most %zu steps a reference are measured (SPEC §6); "
                    "use a longer period or a shorter duration_s",
                    n, s.duration_s, kMaxReferenceSteps);
      throw_input_error(file, path + "/reference/" + axis, why);
    }
  }
  if (auto ic = o.object("initial_state")) parse_initial(*ic, s.initial);
  if (auto p = o.object("plant")) {
    if (auto sc = p->object("scale")) {
      s.plant.scale.clear();
      for (const VehicleField& f : vehicle_fields()) {
        const std::string name(f.name);
        if (sc->has(name)) s.plant.scale.push_back({name, sc->positive(name, 1.0)});
      }
      sc->finish();
    }
    if (auto m = p->object("mass")) s.plant.mass = parse_mass_profile(*m, 0.486);
    p->finish();
  }
  o.finish();
  return s;
}

std::vector<std::pair<std::string, double>> parse_gains(const nlohmann::json& doc,
                                                        const std::string& file,
                                                        ControllerKind kind, ScenarioKind scenario,
                                                        const std::string& base_path) {
  const nlohmann::json* gains = &doc;
  std::string path = base_path;
  if (doc.is_object() && doc.contains("best") && doc.contains("schema")) {
    // A tune report: take best.gains.
    if (!doc["best"].is_object() || !doc["best"].contains("gains"))
      throw_input_error(file, "/best/gains", "missing: a tune report must have best.gains");
    gains = &doc["best"]["gains"];
    path = "/best/gains";
  } else if (doc.is_object() && doc.contains("gains") && doc["gains"].is_object()) {
    gains = &doc["gains"];
    path = "/gains";
  }
  JsonObject g(*gains, file, path);
  const NamedGains known = default_gains(kind, scenario);
  std::vector<std::pair<std::string, double>> out;
  for (auto it = gains->begin(); it != gains->end(); ++it) {
    if (it.key() == "schema") {
      g.get("schema");
      continue;
    }
    if (!known.contains(it.key()))
      g.fail(it.key(), "unknown gain for " + std::string(law_name(kind, scenario)) +
                           " (expected one of: " + join_names(known.names()) + ")");
    out.push_back({it.key(), g.non_negative(it.key(), 0.0)});
  }
  g.finish();
  return out;
}

Config parse_config(const nlohmann::json& doc, const std::string& file) {
  JsonObject top(doc, file, "");
  Config c = default_config();
  Mission& m = c.mission;
  if (auto schema = top.string("schema"))
    if (*schema != "quadtune.config/1")  // the one version there is; a newer file may mean more
      top.fail("schema", "expected \"quadtune.config/1\", got \"" + schema->substr(0, 40) + "\"");
  if (const nlohmann::json* v = top.get("vehicle"))
    m.vehicle = parse_vehicle(*v, file, "/vehicle", m.vehicle);
  if (const nlohmann::json* ctl = top.get("controller")) {
    m.controller = parse_controller(*ctl, file, m.controller);
    c.controller_given = true;
  }
  if (const nlohmann::json* g = top.get("gains")) {
    if (!g->is_object())
      top.fail("gains", "expected an object of named gains, got " + describe(*g));
    c.gains_json = *g;
  }
  if (top.has("scenario") && top.has("scenarios"))
    top.fail("scenarios", "give either scenario or scenarios, not both");
  c.scenarios_given = top.has("scenario") || top.has("scenarios");
  if (const nlohmann::json* s = top.get("scenario")) {
    c.scenarios = {parse_scenario(*s, file, "/scenario")};
  } else if (const nlohmann::json* list = top.get("scenarios")) {
    if (!list->is_array() || list->empty())
      top.fail("scenarios", "expected a non-empty array of scenarios, got " + describe(*list));
    c.scenarios.clear();
    for (size_t i = 0; i < list->size(); ++i)
      c.scenarios.push_back(parse_scenario((*list)[i], file, "/scenarios/" + std::to_string(i)));
  }
  m.scenario = c.scenarios.front();
  if (!c.controller_given && m.scenario.kind != ScenarioKind::kQuadrotor)
    m.controller.kind = default_controller(m.scenario.kind);  // the examples' own adaptive law
  if (!c.gains_json.is_null())
    m.gains = parse_gains(c.gains_json, file, m.controller.kind, m.scenario.kind, "/gains");
  if (auto sim = top.object("simulation")) m.simulation = parse_simulation(*sim, m.simulation);
  if (const nlohmann::json* t = top.get("tuning")) {
    if (!t->is_object()) top.fail("tuning", "expected an object, got " + describe(*t));
    c.tuning = *t;
  }
  top.finish();
  check_sensing_period(m, file, "/vehicle/sensing");
  return c;
}

void check_sensing_period(const Mission& m, const std::string& file, const std::string& path) {
  const double T = m.simulation.dt_s * m.simulation.controller_period_steps;
  if (const std::string why = sensing_problem(m.vehicle.sensing, T); !why.empty())
    throw_input_error(file, path, why);
}

}  // namespace quadtune
