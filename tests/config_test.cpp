// User scenarios and configs from JSON reach the library as the JSON says (DESIGN "config").
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "quadtune/io/config.hpp"

using namespace quadtune;

TEST_CASE("A user scenario sets references, initial state and plant perturbations", "[io]") {
  const auto doc = nlohmann::json::parse(R"({
    "vehicle": {"mass": 0.52, "motor": {"max_voltage": 11.1}},
    "controller": {"type": "backstepping", "allocation": "naive", "max_tilt_deg": 25,
                   "reference_bandwidth_rad_s": 1.5},
    "gains": {"roll.k1": 6},
    "scenario": {
      "name": "box", "duration_s": 12,
      "reference": {"x": {"type": "piecewise", "times_s": [2, 6], "values": [0, 1, -1]},
                    "z": 4, "psi": {"type": "sine", "amplitude": 0.2, "frequency_rad_s": 0.5}},
      "initial_state": {"position": [0, 0, 1], "attitude_rad": [0.1, 0, 0]},
      "plant": {"scale": {"Iy": 1.3, "motor.b": 0.9},
                "mass": {"profile": "step", "initial_kg": 0.6, "final_kg": 0.5, "time_s": 5}}},
    "simulation": {"dt_s": 0.0005, "controller_period_steps": 4}
  })");
  const Config c = parse_config(doc, "test.json");
  const Mission& m = c.mission;
  CHECK(m.vehicle.mass == 0.52);
  CHECK(m.vehicle.motor.max_voltage == 11.1);
  CHECK(m.controller.kind == ControllerKind::kBackstepping);
  CHECK(m.controller.drive.allocation == AllocationMode::kNaiveClamp);
  CHECK(m.controller.backstepping.reference_bandwidth_rad_s == 1.5);
  CHECK(m.controller.backstepping.attitude_filter_bandwidth_rad_s == 20.0);
  CHECK(m.controller.backstepping.max_tilt_deg == 25.0);
  REQUIRE(m.gains.size() == 1);
  CHECK(mission_gains(m).get("roll.k1") == 6.0);
  CHECK(mission_gains(m).get("roll.k2") == 8.0);  // the default stays
  CHECK(m.scenario.name == "box");
  CHECK(m.scenario.duration_s == 12.0);
  CHECK(m.scenario.reference.x.at(3.0).value == 1.0);
  CHECK(m.scenario.reference.z.at(7.0).value == 4.0);
  CHECK(m.scenario.reference.psi.at(1.0).rate == Approx(0.2 * 0.5 * std::cos(0.5)));
  CHECK(m.simulation.dt_s == 0.0005);
  CHECK(m.simulation.controller_period_steps == 4);
  // The plant is perturbed; the controller's nominal vehicle is not.
  const QuadrotorPlant plant = make_plant(m.vehicle, m.scenario);
  CHECK(plant.params.Iy == Approx(1.3 * 3.8278e-3));
  CHECK(plant.params.motor.b == Approx(0.9 * 280.19));
  CHECK(m.vehicle.Iy == 3.8278e-3);
  CHECK(plant.mass.at(4.9) == 0.6);
  CHECK(plant.mass.at(5.0) == 0.5);
  const QuadState<double> x0 = initial_state(plant, m.scenario);
  CHECK(x0[idx::z] == 1.0);
  CHECK(x0[idx::phi] == 0.1);
  // Rotors start at the hover speed of the plant's initial mass: sqrt(0.6 g / (4 Kp)).
  CHECK(x0[idx::w1] == Approx(std::sqrt(0.6 * 9.81 / (4 * 2.9842e-5))));
}

TEST_CASE("The embedded default is the thesis vehicle, PID and aerodrome", "[io]") {
  const Config c = default_config();
  CHECK(c.mission.controller.kind == ControllerKind::kPid);
  CHECK(c.mission.scenario.name == "aerodrome");
  CHECK(c.mission.vehicle.mass == 0.486);
  CHECK(mission_gains(c.mission).get("U3.kd") == 4.0);  // Table 3.3
}
