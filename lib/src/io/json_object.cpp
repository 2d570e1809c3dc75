#include "quadtune/io/json_object.hpp"

#include <cmath>

namespace quadtune {

void throw_input_error(const std::string& file, const std::string& path,
                       const std::string& message) {
  // A path holds the user's keys, which may be any length: shown cut, as names are.
  constexpr std::size_t kMaxPathChars = 120;
  const std::string shown = path.empty() ? "/"
                            : path.size() <= kMaxPathChars
                                ? path
                                : path.substr(0, kMaxPathChars - 3) + "...";
  throw InputError(file + ": " + shown + ": " + message);
}

std::string describe(const nlohmann::json& value) {
  std::string s = value.dump();
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

JsonObject::JsonObject(const nlohmann::json& value, std::string file, std::string path)
    : j_(value), file_(std::move(file)), path_(std::move(path)) {
  if (!j_.is_object()) throw_input_error(file_, path_, "expected an object, got " + describe(j_));
}

void JsonObject::fail(const std::string& key, const std::string& what) const {
  throw_input_error(file_, path_of(key), what);
}

const nlohmann::json* JsonObject::get(const std::string& key) {
  auto it = j_.find(key);
  if (it == j_.end()) return nullptr;
  read_.insert(key);
  return &*it;
}

std::optional<JsonObject> JsonObject::object(const std::string& key) {
  const nlohmann::json* v = get(key);
  if (!v) return std::nullopt;
  return JsonObject(*v, file_, path_of(key));
}

std::optional<double> JsonObject::number(const std::string& key) {
  const nlohmann::json* v = get(key);
  if (!v) return std::nullopt;
  if (!v->is_number()) fail(key, "expected a number, got " + describe(*v));
  const double d = v->get<double>();
  if (!std::isfinite(d)) fail(key, "expected a finite number, got " + describe(*v));
  return d;
}

double JsonObject::number(const std::string& key, double fallback) {
  return number(key).value_or(fallback);
}

double JsonObject::positive(const std::string& key, double fallback) {
  const auto d = number(key);
  if (d && !(*d > 0.0)) fail(key, "expected a positive finite number, got " + describe(*get(key)));
  return d.value_or(fallback);
}

double JsonObject::non_negative(const std::string& key, double fallback) {
  const auto d = number(key);
  if (d && !(*d >= 0.0)) fail(key, "expected a finite number >= 0, got " + describe(*get(key)));
  return d.value_or(fallback);
}

int JsonObject::positive_integer(const std::string& key, int fallback) {
  const nlohmann::json* v = get(key);
  if (!v) return fallback;
  if (!v->is_number_integer() || v->get<long long>() < 1 || v->get<long long>() > 1'000'000'000)
    fail(key, "expected a positive integer, got " + describe(*v));
  return static_cast<int>(v->get<long long>());
}

bool JsonObject::boolean(const std::string& key, bool fallback) {
  const nlohmann::json* v = get(key);
  if (!v) return fallback;
  if (!v->is_boolean()) fail(key, "expected true or false, got " + describe(*v));
  return v->get<bool>();
}

std::optional<std::string> JsonObject::string(const std::string& key) {
  const nlohmann::json* v = get(key);
  if (!v) return std::nullopt;
  if (!v->is_string()) fail(key, "expected a string, got " + describe(*v));
  return v->get<std::string>();
}

std::string JsonObject::string(const std::string& key, const std::string& fallback) {
  return string(key).value_or(fallback);
}

std::optional<std::vector<double>> JsonObject::numbers(const std::string& key, size_t size) {
  const nlohmann::json* v = get(key);
  if (!v) return std::nullopt;
  const std::string expected =
      size ? "an array of " + std::to_string(size) + " finite numbers" : "an array of numbers";
  if (!v->is_array() || (size && v->size() != size))
    fail(key, "expected " + expected + ", got " + describe(*v));
  std::vector<double> out;
  for (size_t i = 0; i < v->size(); ++i) {
    const nlohmann::json& e = (*v)[i];
    if (!e.is_number() || !std::isfinite(e.get<double>()))
      throw_input_error(file_, path_of(key) + "/" + std::to_string(i),
                        "expected a finite number, got " + describe(e));
    out.push_back(e.get<double>());
  }
  return out;
}

void JsonObject::finish() const {
  for (auto it = j_.begin(); it != j_.end(); ++it)
    if (!read_.count(it.key())) fail(it.key(), "unknown key");
}

}  // namespace quadtune
