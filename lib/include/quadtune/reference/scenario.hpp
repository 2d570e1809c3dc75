// Scenarios (SPEC §5): a reference, a duration, an initial state and how the plant differs from
// the controller's nominal model. The thesis scenarios are built in by name; user scenarios come
// from JSON (io/config.hpp).
//
//   Scenario s = builtin_scenario("aerodrome").value();
//   QuadrotorPlant plant = make_plant(thesis_vehicle(), s);   // perturbed plant
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "quadtune/model/mass_profile.hpp"
#include "quadtune/model/quadrotor.hpp"
#include "quadtune/reference/signal.hpp"

namespace quadtune {

// Position and yaw references; in attitude mode φd and θd are given directly and the x/y loops
// are open (thesis 4.37).
struct QuadReference {
  Signal x = Signal::constant(0.0);      // [m]
  Signal y = Signal::constant(0.0);      // [m]
  Signal z = Signal::constant(0.0);      // [m]
  Signal psi = Signal::constant(0.0);    // [rad]
  bool attitude_mode = false;            // true: phi/theta below replace the x/y loops
  Signal phi = Signal::constant(0.0);    // [rad]
  Signal theta = Signal::constant(0.0);  // [rad]
};

// Every reference of a mission at one time, with rates and accelerations. The flight kernel
// (sim/flight.hpp) samples them once a step for the law and the metrics alike.
struct QuadReferenceSample {
  SignalSample x, y, z, psi;  // [m], [m], [m], [rad]
  SignalSample phi, theta;    // [rad]; attitude mode only (zero otherwise)
};

inline QuadReferenceSample sample_references(const QuadReference& r, double t) {
  QuadReferenceSample s{r.x.at(t), r.y.at(t), r.z.at(t), r.psi.at(t), {}, {}};
  if (r.attitude_mode) {
    s.phi = r.phi.at(t);
    s.theta = r.theta.at(t);
  }
  return s;
}

// How the plant differs from the nominal vehicle: multiplicative factors on named vehicle fields
// and an optional mass profile (which replaces the nominal mass).
struct PlantPerturbation {
  std::vector<std::pair<std::string, double>> scale;  // e.g. {"Iy", 1.3}, {"Kfaz", 3.0}
  std::optional<MassProfile> mass;
  // The profile's kilograms are the thesis vehicle's (a built-in scenario): another vehicle
  // flies it scaled by its own mass over the thesis's 0.486 kg.
  bool mass_of_thesis_vehicle = false;
  double mass_scale = 1.0;  // multiplies the whole mass profile (robust sampling)
  std::array<double, 4> motor_efficiency{1.0, 1.0, 1.0, 1.0};  // see QuadrotorPlant
  std::uint64_t noise_stream = 0;  // see QuadrotorPlant (robust sampling: the sample's index)
};

struct InitialCondition {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();    // [m]
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();    // [m/s]
  Eigen::Vector3d attitude = Eigen::Vector3d::Zero();    // φ θ ψ [rad]
  Eigen::Vector3d body_rates = Eigen::Vector3d::Zero();  // p q r [rad/s]
  std::optional<double> rotor_speed_rad_s;               // default: hover of the plant's mass
};

enum class ScenarioKind { kQuadrotor, kMrac, kRotor };

struct Scenario {
  std::string name;
  std::string description;
  ScenarioKind kind = ScenarioKind::kQuadrotor;
  double duration_s = 50.0;
  QuadReference reference;
  InitialCondition initial;
  PlantPerturbation plant;
  Signal scalar_reference = Signal::constant(0.0);  // r(t) of mrac-*, ωd(t) of rotor-asmc
};

// The thesis scenarios: helix, helix-climb, aerodrome, adaptive-yaw, adaptive-altitude,
// mrac-constant, mrac-sine, rotor-asmc.
std::optional<Scenario> builtin_scenario(const std::string& name);
const std::vector<std::string>& builtin_scenario_names();

// The plant a scenario flies: the nominal vehicle with the scenario's perturbations.
QuadrotorPlant make_plant(const VehicleParams& nominal, const Scenario& s);

// The 16-element initial state of a quadrotor scenario for that plant.
QuadState<double> initial_state(const QuadrotorPlant& plant, const Scenario& s);

}  // namespace quadtune
