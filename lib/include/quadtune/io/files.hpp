// Reading input files and writing output files atomically (temporary file, then rename), so a
// failed or interrupted run never leaves a half-written output.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace quadtune {

// Parses a JSON file; InputError names the file (and line/column) when it is missing or
// malformed.
nlohmann::json read_json_file(const std::string& path);

// Writes `content` to `path` via `path.tmp-<pid>` and rename(2). Throws std::runtime_error.
void write_file_atomic(const std::string& path, const std::string& content);

}  // namespace quadtune
