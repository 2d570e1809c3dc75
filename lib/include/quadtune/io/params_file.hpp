// QGroundControl's parameter file (.params), as it saves and loads a vehicle's parameters:
// comment lines starting with '#', then one parameter per line,
//   vehicle-id  component-id  NAME  value  type
// separated by tabs or spaces; type is MAVLink's MAV_PARAM_TYPE (1–10; 9 is REAL32, PX4's
// floats). The px4 law's gains go out and come back through it (px4_params_*).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "quadtune/control/named_gains.hpp"

namespace quadtune {

struct ParamLine {
  std::string name;
  double value = 0.0;
  int type = 0;  // MAV_PARAM_TYPE
  int line = 0;  // 1-based, for messages
};

// The parameter lines of `text` (read from `file`, for messages). Throws InputError naming the
// file, line and parameter for a malformed line, a non-numeric or non-finite value, an unknown
// type code, a name listed twice.
std::vector<ParamLine> parse_params_text(const std::string& text, const std::string& file);

// Whether `path` names a parameter file (it ends in ".params").
bool is_params_path(const std::string& path);

// The px4 law's gains as a parameter file: the gains the tuner moves (lower < upper), each
// clamped into PX4's documented range, and MC_ROLLRATE_K, MC_PITCHRATE_K, MC_YAWRATE_K = 1 (the
// gains are the parallel form). Values carry 17 significant digits, so they read back exactly.
std::string px4_params_text(const NamedGains& gains, const std::string& comment);

// The px4 law's gains from a vehicle's parameter file: names the law knows, checked against
// PX4's documented ranges (InputError with file, line and name otherwise; a known name must be
// REAL32); MC_*RATE_K other than 1 folded into that axis's P, I and D. Names the law does not
// know are returned in `ignored`.
std::vector<std::pair<std::string, double>> px4_gains_from_params(
    const std::vector<ParamLine>& params, const NamedGains& law_gains, const std::string& file,
    std::vector<std::string>* ignored);

}  // namespace quadtune
