// Vehicles from JSON (config "vehicle", --vehicle): presets, fields, layouts and rotor models.
#include <array>
#include <cstdint>
#include <string>

#include "quadtune/io/config.hpp"
#include "quadtune/io/files.hpp"
#include "quadtune/model/vehicle_fields.hpp"
#include "quadtune/model/vehicle_presets.hpp"

namespace quadtune {
namespace {

std::string preset_names() {
  std::string s;
  for (std::string_view n : vehicle_preset_names()) s += (s.empty() ? "" : ", ") + std::string(n);
  return s;
}

VehicleParams preset(const std::string& name, const std::string& file, const std::string& path) {
  if (auto v = vehicle_preset(name)) return *v;
  throw_input_error(file, path,
                    "unknown vehicle " + quoted_input(name) + " (expected " + preset_names() +
                        ", or an object of vehicle fields)");
}

RotorLayout parse_layout(const nlohmann::json& value, const std::string& file,
                         const std::string& path, double arm_length) {
  if (value.is_string()) {
    const std::string name = value.get<std::string>();
    if (name == "plus") return plus_layout();
    if (name == "x") return x_layout();
    throw_input_error(file, path,
                      "unknown layout " + quoted_input(name) +
                          " (expected \"plus\", \"x\" or {\"rotors\": [...]})");
  }
  JsonObject o(value, file, path);
  const nlohmann::json* rotors = o.get("rotors");
  if (!rotors || !rotors->is_array() || rotors->size() != 4)
    o.fail("rotors", "expected an array of four rotors {\"x_m\", \"y_m\", \"yaw_sign\"}");
  o.finish();
  std::array<double, 4> x{}, y{}, sign{};
  for (int i = 0; i < 4; ++i) {
    JsonObject r((*rotors)[i], file, path + "/rotors/" + std::to_string(i));
    const auto px = r.number("x_m"), py = r.number("y_m"), ps = r.number("yaw_sign");
    if (!px || !py || !ps) r.fail(!px ? "x_m" : !py ? "y_m" : "yaw_sign", "expected a number");
    if (*ps != 1.0 && *ps != -1.0) r.fail("yaw_sign", "expected 1 or -1");
    r.finish();
    x[i] = *px, y[i] = *py, sign[i] = *ps;
  }
  return custom_layout(x, y, sign, arm_length);
}

}  // namespace

VehicleParams parse_vehicle(const nlohmann::json& value, const std::string& file,
                            const std::string& path, const VehicleParams& base) {
  if (value.is_string()) return preset(value.get<std::string>(), file, path);
  JsonObject obj(value, file, path);
  VehicleParams v = base;
  if (auto b = obj.string("base")) v = preset(*b, file, path + "/base");
  for (const VehicleField& f : vehicle_fields()) {
    const std::string name(f.name);
    if (name.rfind("motor.", 0) == 0) continue;
    if (obj.has(name)) f.ref(v) = obj.non_negative(name, 0.0);
  }
  if (auto motor = obj.object("motor")) {
    if (auto model = motor->string("model")) {
      if (*model == "dc_motor")
        v.motor.model = RotorModel::kDcMotor;
      else if (*model == "first_order")
        v.motor.model = RotorModel::kFirstOrder;
      else
        motor->fail("model", "unknown rotor model " + quoted_input(*model) +
                                 " (expected \"dc_motor\" or \"first_order\")");
    }
    for (const VehicleField& f : vehicle_fields()) {
      const std::string name(f.name);
      if (name.rfind("motor.", 0) != 0) continue;
      const std::string key = name.substr(6);
      if (motor->has(key)) f.ref(v) = motor->non_negative(key, 0.0);
    }
    motor->finish();
  }
  if (auto sensing = obj.object("sensing")) {
    for (const SensingField& f : sensing_fields())
      if (sensing->has(f.name)) v.sensing.*f.member = sensing->non_negative(f.name, 0.0);
    if (sensing->has("noise_seed"))
      v.sensing.noise_seed = static_cast<std::uint64_t>(sensing->positive_integer("noise_seed", 1));
    sensing->finish();
  }
  // After the fields: a custom layout's positions are measured against the arm length given.
  if (const nlohmann::json* layout = obj.get("layout"))
    v.layout = parse_layout(*layout, file, path + "/layout", v.arm_length);
  obj.finish();
  std::string why;
  if (!validate(v, &why)) {
    const auto colon = why.find(':');
    std::string field = why.substr(0, colon);
    for (char& ch : field)
      if (ch == '.') ch = '/';
    throw_input_error(file, path + "/" + field, why.substr(colon + 2));
  }
  return v;
}

namespace {

VehicleParams vehicle_argument(const std::string& arg) {
  if (auto v = vehicle_preset(arg)) return *v;
  const bool is_file = arg.size() > 5 && arg.substr(arg.size() - 5) == ".json";
  if (!is_file)
    throw InputError("--vehicle: unknown vehicle " + quoted_input(arg) + " (expected " +
                     preset_names() + ", or a vehicle JSON file)");
  return parse_vehicle(read_json_file(arg), arg, "", thesis_vehicle());
}

}  // namespace

void apply_vehicle_argument(Mission& m, const std::string& arg) {
  m.vehicle = vehicle_argument(arg);
  check_sensing_period(m, "--vehicle " + arg, "/sensing");
}

}  // namespace quadtune
