#include "quadtune/reference/scenario.hpp"

#include <cmath>
#include <numbers>

#include "quadtune/model/vehicle_fields.hpp"

namespace quadtune {
namespace {

constexpr double kPi = std::numbers::pi;

Scenario helix() {
  Scenario s;
  s.name = "helix";
  s.description = "PID scenario 1 (3.12): circle of radius 1 m at 25 m, yaw pulse pi/8 / 25 s";
  s.reference.x = Signal::sine(1.0, 0.25, 30.0);  // sin(0.25 t + 30), phase in rad as printed
  s.reference.y = Signal::sine(1.0, 0.25, 30.0 + kPi / 2.0);  // cos(0.25 t + 30)
  s.reference.z = Signal::constant(25.0);
  s.reference.psi = Signal::pulse(kPi / 8.0, 25.0);
  return s;
}

Scenario helix_climb() {
  Scenario s = helix();
  s.name = "helix-climb";
  s.description = "backstepping scenario 1 (3.31): circle while climbing zd = t, yaw pulse 1 rad";
  s.reference.z = Signal::ramp(1.0);
  s.reference.psi = Signal::pulse(1.0, 20.0);
  return s;
}

Scenario aerodrome() {
  Scenario s;
  s.name = "aerodrome";
  s.description = "scenario 2 (3.13/3.32): rectangular aerodrome circuit at 5 m, then landing";
  s.reference.x = Signal::piecewise({5.0, 20.0}, {0.0, 5.0, -7.0});
  s.reference.y = Signal::piecewise({15.0, 35.0}, {0.0, 5.0, -7.0});
  s.reference.z = Signal::piecewise({40.0}, {5.0, 0.0});
  s.reference.psi = Signal::pulse(kPi / 8.0, 25.0);
  return s;
}

Scenario adaptive_yaw() {
  Scenario s;
  s.name = "adaptive-yaw";
  s.description = "(4.35) altitude steps and a yaw sine; plant Iy = 1.3 Ix, Kfaz x3";
  s.reference.z = Signal::piecewise({15.0, 35.0}, {0.0, 20.0, 5.0});
  s.reference.psi = Signal::sine(kPi / 4.0, 0.5);
  s.plant.scale = {{"Iy", 1.3}, {"Kfaz", 3.0}};
  return s;
}

Scenario adaptive_altitude() {
  Scenario s;
  s.name = "adaptive-altitude";
  s.description =
      "(4.37) altitude step to 20 m at 20 s, level attitude from a tilted start; "
      "plant mass 0.60 -> 0.50 kg, Kfdz x10";
  s.reference.z = Signal::piecewise({20.0}, {0.0, 20.0});
  s.reference.attitude_mode = true;
  s.initial.attitude = {kPi / 3.0, kPi / 6.0, 1.0};
  s.plant.scale = {{"Kfdz", 10.0}};
  s.plant.mass = MassProfile::ramp(0.60, 0.50, 0.0, 50.0);
  s.plant.mass_of_thesis_vehicle = true;
  return s;
}

Scenario mrac(const std::string& name, Signal r, const std::string& description) {
  Scenario s;
  s.name = name;
  s.description = description;
  s.kind = ScenarioKind::kMrac;
  s.duration_s = 20.0;
  s.scalar_reference = std::move(r);
  return s;
}

Scenario rotor_asmc() {
  Scenario s;
  s.name = "rotor-asmc";
  s.description = "(4.1-4.10) adaptive sliding-mode rotor speed control, wd = 200 + 50 sin 2t";
  s.kind = ScenarioKind::kRotor;
  s.duration_s = 20.0;
  s.scalar_reference = Signal::sine(50.0, 2.0, 0.0, 200.0);
  return s;
}

}  // namespace

const std::vector<std::string>& builtin_scenario_names() {
  static const std::vector<std::string> names = {
      "helix",         "helix-climb", "aerodrome", "adaptive-yaw", "adaptive-altitude",
      "mrac-constant", "mrac-sine",   "rotor-asmc"};
  return names;
}

std::optional<Scenario> builtin_scenario(const std::string& name) {
  if (name == "helix") return helix();
  if (name == "helix-climb") return helix_climb();
  if (name == "aerodrome") return aerodrome();
  if (name == "adaptive-yaw") return adaptive_yaw();
  if (name == "adaptive-altitude") return adaptive_altitude();
  if (name == "mrac-constant")
    return mrac(name, Signal::constant(4.0), "(1.1-1.5) MRAC of y' = y + 3u, r = 4");
  if (name == "mrac-sine")
    return mrac(name, Signal::sine(4.0, 3.0), "(1.1-1.5) MRAC of y' = y + 3u, r = 4 sin 3t");
  if (name == "rotor-asmc") return rotor_asmc();
  return std::nullopt;
}

QuadrotorPlant make_plant(const VehicleParams& nominal, const Scenario& s) {
  QuadrotorPlant plant = QuadrotorPlant::nominal(nominal);
  for (const auto& [name, factor] : s.plant.scale) {
    const VehicleField* f = find_vehicle_field(name);
    if (f) f->ref(plant.params) *= factor;  // names were validated where the scenario was read
  }
  plant.mass = s.plant.mass.value_or(MassProfile::constant(plant.params.mass));
  const double thesis_mass = thesis_vehicle().mass;
  if (s.plant.mass && s.plant.mass_of_thesis_vehicle && nominal.mass != thesis_mass) {
    plant.mass.initial_kg *= nominal.mass / thesis_mass;
    plant.mass.final_kg *= nominal.mass / thesis_mass;
  }
  plant.mass.initial_kg *= s.plant.mass_scale;
  plant.mass.final_kg *= s.plant.mass_scale;
  plant.motor_efficiency = s.plant.motor_efficiency;
  plant.noise_stream = s.plant.noise_stream;
  plant.params.mass = plant.mass.at(0.0);
  return plant;
}

QuadState<double> initial_state(const QuadrotorPlant& plant, const Scenario& s) {
  QuadState<double> x = QuadState<double>::Zero();
  const InitialCondition& ic = s.initial;
  x.segment<3>(idx::x) = ic.position;
  x.segment<3>(idx::vx) = ic.velocity;
  x.segment<3>(idx::phi) = ic.attitude;
  x.segment<3>(idx::p) = ic.body_rates;
  const double hover =
      std::sqrt(plant.mass.at(0.0) * kGravity / (4.0 * plant.params.lift_coefficient));
  x.tail<4>().setConstant(ic.rotor_speed_rad_s.value_or(hover));
  return x;
}

}  // namespace quadtune
