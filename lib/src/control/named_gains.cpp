#include "quadtune/control/named_gains.hpp"

#include <cassert>

namespace quadtune {

std::optional<size_t> NamedGains::index_of(std::string_view name) const {
  for (size_t i = 0; i < specs_.size(); ++i)
    if (specs_[i].name == name) return i;
  return std::nullopt;
}

double NamedGains::get(std::string_view name) const {
  const auto i = index_of(name);
  assert(i && "unknown gain");
  return specs_[*i].value;
}

bool NamedGains::set(std::string_view name, double value) {
  const auto i = index_of(name);
  if (!i) return false;
  specs_[*i].value = value;
  return true;
}

std::vector<std::string> NamedGains::names() const {
  std::vector<std::string> out;
  for (const GainSpec& s : specs_) out.push_back(s.name);
  return out;
}

std::vector<double> NamedGains::values() const {
  std::vector<double> out;
  for (const GainSpec& s : specs_) out.push_back(s.value);
  return out;
}

}  // namespace quadtune
