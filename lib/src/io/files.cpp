#include "quadtune/io/files.hpp"

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "quadtune/io/input_error.hpp"

namespace quadtune {

nlohmann::json read_json_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  try {
    return nlohmann::json::parse(buffer.str());
  } catch (const nlohmann::json::parse_error& e) {
    // e.what() is "[json.exception.parse_error.101] parse error at line L, column C: ..."
    std::string what = e.what();
    const auto pos = what.find("] ");
    throw InputError(
        path + ": malformed JSON: " + (pos == std::string::npos ? what : what.substr(pos + 2)));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": malformed JSON: " + std::string(e.what()));
  }
}

namespace {

std::string stage(const std::string& path, const std::string& content) {
  const std::string tmp = path + ".tmp-" + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(path + ": cannot open for writing (" + tmp + ")");
    out << content;
    out.flush();
    if (!out) {
      std::remove(tmp.c_str());
      throw InputError(path + ": write failed");
    }
  }
  return tmp;
}

}  // namespace

void write_file_atomic(const std::string& path, const std::string& content) {
  AtomicOutputs out;
  out.add(path, content);
  out.commit();
}

void AtomicOutputs::add(const std::string& path, const std::string& content) {
  pending_.push_back({path, content});
}

void AtomicOutputs::commit() {
  for (const auto& [path, content] : pending_) staged_.push_back({path, stage(path, content)});
  for (const Staged& s : staged_)
    if (std::rename(s.tmp.c_str(), s.path.c_str()) != 0)
      throw InputError(s.path + ": cannot rename " + s.tmp + " into place");
  staged_.clear();
  pending_.clear();
}

AtomicOutputs::~AtomicOutputs() {
  for (const Staged& s : staged_) std::remove(s.tmp.c_str());
}

}  // namespace quadtune
