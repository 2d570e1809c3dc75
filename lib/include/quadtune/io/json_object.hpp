// Strict reading of one JSON object of an input file. Every read key is remembered, so that
// `finish()` can reject the keys nobody asked for; every error names the file and JSON path.
//
//   JsonObject vehicle(doc["vehicle"], "config.json", "/vehicle");
//   double m = vehicle.positive("mass", 0.486);
//   vehicle.finish();   // "config.json: /vehicle/masss: unknown key"
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "quadtune/io/input_error.hpp"

namespace quadtune {

class JsonObject {
 public:
  // Throws InputError unless `value` is an object.
  JsonObject(const nlohmann::json& value, std::string file, std::string path);

  bool has(const std::string& key) const { return j_.contains(key); }
  // The raw value of a key (marks it read), or nullptr.
  const nlohmann::json* get(const std::string& key);
  // The raw value of a key without marking it read (a check before the typed read), or nullptr.
  const nlohmann::json* peek(const std::string& key) const {
    const auto it = j_.find(key);
    return it == j_.end() ? nullptr : &*it;
  }
  // A nested object.
  std::optional<JsonObject> object(const std::string& key);

  std::optional<double> number(const std::string& key);  // finite
  double number(const std::string& key, double fallback);
  double positive(const std::string& key, double fallback);      // > 0, finite
  double non_negative(const std::string& key, double fallback);  // >= 0, finite
  int positive_integer(const std::string& key, int fallback);
  bool boolean(const std::string& key, bool fallback);
  std::optional<std::string> string(const std::string& key);
  std::string string(const std::string& key, const std::string& fallback);
  // An array of finite numbers; `size` > 0 requires exactly that many.
  std::optional<std::vector<double>> numbers(const std::string& key, size_t size = 0);

  // Throws for the first key that was not read.
  void finish() const;

  [[noreturn]] void fail(const std::string& key, const std::string& what) const;
  std::string path_of(const std::string& key) const { return path_ + "/" + key; }
  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }

 private:
  const nlohmann::json& j_;
  std::string file_, path_;
  std::set<std::string> read_;
};

// "file: path: message" as an InputError.
[[noreturn]] void throw_input_error(const std::string& file, const std::string& path,
                                    const std::string& message);

// A short rendering of a JSON value for error messages (`got ...`).
std::string describe(const nlohmann::json& value);

}  // namespace quadtune
