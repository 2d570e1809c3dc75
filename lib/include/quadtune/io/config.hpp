// JSON configuration → Mission (DESIGN "config"): top-level keys `schema`, `vehicle`,
// `controller`, `gains`, `scenario` or `scenarios`, `simulation`, `tuning`; anything else is an
// error. A missing key takes the default; bad values throw InputError naming file and path.
//
//   {"vehicle": {"mass": 0.5, "motor": {"max_voltage": 11.1}},
//    "controller": {"type": "pid", "allocation": "naive"},
//    "gains": {"U3.kd": 0.8},
//    "scenario": "aerodrome",
//    "simulation": {"dt_s": 0.001, "controller_period_steps": 2}}
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "quadtune/io/json_object.hpp"
#include "quadtune/sim/mission.hpp"

namespace quadtune {

struct Config {
  Mission mission;                  // the first (or only) scenario in mission.scenario
  std::vector<Scenario> scenarios;  // every scenario, in order (at least one)
  nlohmann::json tuning;            // the `tuning` object, for quadtune-tune (null if absent)
  nlohmann::json gains_json;        // the raw `gains` object (re-read if --controller changes)
  bool controller_given = false;    // the config named a controller
  bool scenarios_given = false;     // the config gave `scenario` or `scenarios`
};

// The embedded default: thesis vehicle, thesis PID gains, `aerodrome`.
Config default_config();

Config parse_config(const nlohmann::json& doc, const std::string& file);

// A vehicle: a preset name ("thesis", "x500", "crazyflie") or an object of SPEC §3 fields over
// its "base" preset (else over `base`), with "layout" ("plus", "x" or {"rotors": [{"x_m",
// "y_m", "yaw_sign"} × 4]}), "motor" {"model": "dc_motor" | "first_order", ...} and "sensing"
// {SensingParams' fields, "noise_seed"} (model/sensing.hpp).
VehicleParams parse_vehicle(const nlohmann::json& value, const std::string& file,
                            const std::string& path, const VehicleParams& base);
// --vehicle NAME|FILE: a preset, or a JSON file holding a vehicle (an object as above), as
// the mission's vehicle; its sensing checked against the mission's controller period
// (check_sensing_period, path "/sensing" of "--vehicle ARG").
void apply_vehicle_argument(Mission& m, const std::string& arg);
// Throws InputError (file, path) when the vehicle's sensing cannot be flown at the mission's
// controller period: a cutoff or estimate rate at or above its Nyquist frequency, a delay of
// more than kMaxDelayPeriods periods.
void check_sensing_period(const Mission& m, const std::string& file, const std::string& path);
Signal parse_signal(const nlohmann::json& value, const std::string& file, const std::string& path);
// A scenario: a built-in name (string) or a user scenario object.
Scenario parse_scenario(const nlohmann::json& value, const std::string& file,
                        const std::string& path);

// Gains for `kind` from a gains object {"x.kp": 0.1, ...}, a config fragment {"gains": {...}}
// or a tune report (its best.gains). Unknown names, negative or non-finite values throw.
std::vector<std::pair<std::string, double>> parse_gains(const nlohmann::json& doc,
                                                        const std::string& file,
                                                        ControllerKind kind, ScenarioKind scenario,
                                                        const std::string& base_path = "");

}  // namespace quadtune
