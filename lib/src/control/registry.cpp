#include "quadtune/control/registry.hpp"

#include "quadtune/control/mrac.hpp"
#include "quadtune/control/rotor_asmc.hpp"

namespace quadtune {

const std::vector<LawEntry>& laws() {
  static const std::vector<LawEntry> table = [] {
    std::vector<LawEntry> t;
    // The quadrotor laws from their one list (quadrotor_laws.hpp): linearized through Jets and
    // tuned with Jet gradients.
    for_each_quadrotor_law([&]<typename Entry>(std::type_identity<Entry>, ControllerKind kind) {
      t.push_back({Entry::kName,
                   kind,
                   ScenarioKind::kQuadrotor,
                   &Entry::template Class<double>::default_gains,
                   Linearization::kContinuousJet,
                   true,
                   {Entry::kAdaptationGains.begin(), Entry::kAdaptationGains.end()},
                   Entry::kShowcaseScenario});
      if constexpr (requires { &Entry::gains_for_vehicle; })
        t.back().gains_for_vehicle = &Entry::gains_for_vehicle;
      if constexpr (requires { Entry::kTiltLimitGain; })
        t.back().tilt_limit_gain = Entry::kTiltLimitGain;
      if constexpr (requires { Entry::kDefaultOptimizer; })
        t.back().default_optimizer = Entry::kDefaultOptimizer;
    });
    // The single-state examples of the adaptive controller (with_tracking_law).
    t.push_back({"mrac",
                 ControllerKind::kAdaptive,
                 ScenarioKind::kMrac,
                 &Mrac::default_gains,
                 Linearization::kNone,
                 false,
                 {},
                 "mrac-sine"});
    t.push_back({"rotor-asmc",
                 ControllerKind::kAdaptive,
                 ScenarioKind::kRotor,
                 &RotorAsmc::default_gains,
                 Linearization::kNone,
                 false,
                 {},
                 "rotor-asmc"});
    return t;
  }();
  return table;
}

std::vector<const LawEntry*> quadrotor_laws() {
  std::vector<const LawEntry*> out;
  for (const LawEntry& e : laws())
    if (e.scenarios == ScenarioKind::kQuadrotor) out.push_back(&e);
  return out;
}

namespace {

const LawEntry* find_law(ControllerKind kind, ScenarioKind scenario) {
  for (const LawEntry& e : laws())
    if (e.controller == kind && e.scenarios == scenario) return &e;
  return nullptr;
}

// The controllers' command-line names, in QuadrotorLaws order (its entries' kController).
struct ControllerName {
  ControllerKind kind;
  std::string_view name;
};
const std::vector<ControllerName>& controller_names() {
  static const std::vector<ControllerName> names = [] {
    std::vector<ControllerName> n;
    for_each_quadrotor_law([&]<typename Entry>(std::type_identity<Entry>, ControllerKind kind) {
      n.push_back({kind, Entry::kController});
    });
    return n;
  }();
  return names;
}

}  // namespace

const LawEntry& law_of(ControllerKind kind, ScenarioKind scenario) {
  if (const LawEntry* e = find_law(kind, scenario)) return *e;
  // A controller that does not fly this kind of scenario (the edge refuses it with
  // controller_flies): the scenario's own law, so that names and gains still resolve.
  return *find_law(default_controller(scenario), scenario);
}

bool controller_flies(ControllerKind kind, const Scenario& s) {
  return find_law(kind, s.kind) != nullptr;
}

const std::vector<ControllerKind>& controller_kinds() {
  static const std::vector<ControllerKind> kinds = [] {
    std::vector<ControllerKind> k;
    for (const ControllerName& c : controller_names()) k.push_back(c.kind);
    return k;
  }();
  return kinds;
}

std::string_view controller_name(ControllerKind k) {
  for (const ControllerName& c : controller_names())
    if (c.kind == k) return c.name;
  return "?";
}

bool parse_controller_name(std::string_view name, ControllerKind* out) {
  for (const ControllerName& c : controller_names())
    if (c.name == name) {
      *out = c.kind;
      return true;
    }
  return false;
}

std::string controller_names_help() {
  std::string s;
  const std::vector<ControllerName>& names = controller_names();
  const size_t n = names.size();
  for (size_t i = 0; i < n; ++i)
    s += std::string(i == 0 ? "" : i + 1 == n ? " or " : ", ") + std::string(names[i].name);
  return s;
}

ControllerKind default_controller(ScenarioKind scenario) {
  for (const LawEntry& e : laws())
    if (e.scenarios == scenario) return e.controller;
  return ControllerKind::kPid;
}

}  // namespace quadtune
