#include "quadtune/io/params_file.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <sstream>

#include "quadtune/control/laws/px4.hpp"
#include "quadtune/io/input_error.hpp"

namespace quadtune {
namespace {

constexpr int kReal32 = 9;  // MAV_PARAM_TYPE_REAL32
// A parameter file is a vehicle's few hundred parameters; this bounds what one may hold.
constexpr std::size_t kMaxParamLines = 100000;

std::string where(const std::string& file, int line) {
  return file + ":" + std::to_string(line) + ": ";
}

bool parse_int(const std::string& s, long* out) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(s.c_str(), &end, 10);
  if (errno != 0 || *end != '\0') return false;
  *out = v;
  return true;
}

bool parse_number(const std::string& s, double* out) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (errno == ERANGE || *end != '\0' || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

// 17 significant digits: a double's text that reads back to the same double.
std::string number_text(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}
std::string short_number(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.9g", v);
  return b;
}

// The three rate axes' scale and the gains it multiplies (PX4's MC_*RATE_K).
struct RateScale {
  const char* k;
  const char* gains[3];
};
constexpr RateScale kRateScales[] = {
    {"MC_ROLLRATE_K", {"MC_ROLLRATE_P", "MC_ROLLRATE_I", "MC_ROLLRATE_D"}},
    {"MC_PITCHRATE_K", {"MC_PITCHRATE_P", "MC_PITCHRATE_I", "MC_PITCHRATE_D"}},
    {"MC_YAWRATE_K", {"MC_YAWRATE_P", "MC_YAWRATE_I", "MC_YAWRATE_D"}},
};

}  // namespace

std::vector<ParamLine> parse_params_text(const std::string& text, const std::string& file) {
  std::vector<ParamLine> out;
  std::set<std::string> seen;
  std::istringstream in(text);
  std::string raw;
  int number = 0;
  while (std::getline(in, raw)) {
    ++number;
    if (!raw.empty() && raw.back() == '\r') raw.pop_back();
    const std::size_t first = raw.find_first_not_of(" \t");
    if (first == std::string::npos || raw[first] == '#') continue;
    if (out.size() == kMaxParamLines)
      throw InputError(where(file, number) + "more than 100000 parameters");
    std::istringstream fields(raw);
    std::vector<std::string> f;
    for (std::string s; fields >> s && f.size() < 6;) f.push_back(s);
    if (f.size() != 5)
      throw InputError(where(file, number) +
                       "expected 5 fields (vehicle-id component-id name value type), got " +
                       (f.size() > 5 ? std::string("more") : std::to_string(f.size())));
    long vehicle = 0, component = 0, type = 0;
    ParamLine p;
    p.line = number;
    p.name = f[2];
    const std::string named = where(file, number) + quoted_input(p.name) + ": ";
    if (!parse_int(f[0], &vehicle) || !parse_int(f[1], &component))
      throw InputError(named + "vehicle and component ids must be integers");
    if (!parse_number(f[3], &p.value))
      throw InputError(named + "value " + quoted_input(f[3]) + " is not a finite number");
    if (!parse_int(f[4], &type) || type < 1 || type > 10)
      throw InputError(named + "unknown type code " + quoted_input(f[4]) +
                       " (MAV_PARAM_TYPE 1-10; 9 is REAL32)");
    p.type = static_cast<int>(type);
    if (!seen.insert(p.name).second) throw InputError(named + "listed twice");
    out.push_back(std::move(p));
  }
  return out;
}

bool is_params_path(const std::string& path) {
  const std::string ext = ".params";
  return path.size() > ext.size() && path.compare(path.size() - ext.size(), ext.size(), ext) == 0;
}

std::string px4_params_text(const NamedGains& gains, const std::string& comment) {
  std::string s = "# Onboard parameters for Vehicle 1\n#\n# " + comment +
                  "\n#\n# Vehicle-Id Component-Id Name Value Type\n";
  const auto line = [&](const std::string& name, double v) {
    s += "1\t1\t" + name + "\t" + number_text(v) + "\t" + std::to_string(kReal32) + "\n";
  };
  for (const GainSpec& g : gains.specs()) {
    if (!(g.lower < g.upper)) continue;
    const std::optional<Px4ParameterRange> r = px4_parameter_range(g.name);
    line(g.name, r ? std::clamp(g.value, r->min, r->max) : g.value);
  }
  for (const RateScale& k : kRateScales) line(k.k, 1.0);
  return s;
}

std::vector<std::pair<std::string, double>> px4_gains_from_params(
    const std::vector<ParamLine>& params, const NamedGains& law_gains, const std::string& file,
    std::vector<std::string>* ignored) {
  std::vector<std::pair<std::string, double>> out;
  double scale[3] = {1.0, 1.0, 1.0};
  for (const ParamLine& p : params) {
    int axis = -1;
    for (int a = 0; a < 3; ++a)
      if (p.name == kRateScales[a].k) axis = a;
    if (axis < 0 && !law_gains.contains(p.name)) {
      ignored->push_back(p.name);
      continue;
    }
    const std::string named = where(file, p.line) + quoted_input(p.name) + ": ";
    if (p.type != kReal32)
      throw InputError(named + "PX4 holds it as REAL32 (type 9), the file says type " +
                       std::to_string(p.type));
    const std::optional<Px4ParameterRange> r = px4_parameter_range(p.name);
    if (r && !(p.value >= r->min && p.value <= r->max))
      throw InputError(named + short_number(p.value) + " lies outside PX4's range [" +
                       short_number(r->min) + ", " + short_number(r->max) + "]");
    if (axis >= 0)
      scale[axis] = p.value;
    else
      out.emplace_back(p.name, p.value);
  }
  // The ideal form (K ≠ 1) as the parallel one the law flies.
  for (int a = 0; a < 3; ++a) {
    if (scale[a] == 1.0) continue;
    for (const char* name : kRateScales[a].gains) {
      auto it =
          std::find_if(out.begin(), out.end(), [&](const auto& g) { return g.first == name; });
      if (it == out.end()) it = out.insert(out.end(), {name, law_gains.get(name)});
      it->second *= scale[a];
    }
  }
  return out;
}

}  // namespace quadtune
