// Named, bounded gain vectors (DESIGN principle 6): the tuner, the JSON and the report use the
// same names ("x.kp", "U1.ki", "roll.k1", "gamma.phi", ...).
//
//   NamedGains g = CascadePid::default_gains();
//   g.set("U3.kd", 0.8);
//   double kp = g.get("x.kp");
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace quadtune {

struct GainSpec {
  std::string name;
  double value = 0.0;
  double lower = 0.0;  // bounds for the tuner
  double upper = 0.0;
  std::string unit;  // for reports
};

class NamedGains {
 public:
  NamedGains() = default;
  explicit NamedGains(std::vector<GainSpec> specs) : specs_(std::move(specs)) {}

  size_t size() const { return specs_.size(); }
  const std::vector<GainSpec>& specs() const { return specs_; }
  std::optional<size_t> index_of(std::string_view name) const;
  bool contains(std::string_view name) const { return index_of(name).has_value(); }
  // Value of a gain that exists (asserts otherwise).
  double get(std::string_view name) const;
  // Sets a gain; false if there is no gain of that name.
  bool set(std::string_view name, double value);
  std::vector<std::string> names() const;
  std::vector<double> values() const;

 private:
  std::vector<GainSpec> specs_;
};

// The gains of `g` in the order of `defaults` (a law's default_gains()), as scalars T.
template <typename T, std::size_t N>
std::array<T, N> named_gain_array(const NamedGains& g, const NamedGains& defaults) {
  std::array<T, N> out;
  for (std::size_t i = 0; i < N; ++i) out[i] = T(g.get(defaults.specs()[i].name));
  return out;
}

}  // namespace quadtune
