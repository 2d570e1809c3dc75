#include "quadtune/io/files.hpp"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "quadtune/io/input_error.hpp"

namespace quadtune {

namespace {

// Follows the parser's events to know the JSON path, refuse deep nesting and repeated keys.
class StrictJsonEvents {
 public:
  explicit StrictJsonEvents(std::string file) : file_(std::move(file)) {}

  void on(int depth, nlohmann::json::parse_event_t event, const std::string* key) {
    using E = nlohmann::json::parse_event_t;
    if (depth > kMaxJsonDepth)
      throw InputError(file_ + ": " + shown(path()) + ": nested deeper than " +
                       std::to_string(kMaxJsonDepth) + " levels");
    switch (event) {
      case E::object_start:
      case E::array_start:
        frames_.push_back({event == E::array_start, 0, {}, {}});
        break;
      case E::key: {
        Frame& f = frames_.back();
        if (!f.keys.insert(*key).second)
          throw InputError(file_ + ": " + shown(path() + "/" + *key) + ": duplicate key");
        f.key = *key;
        break;
      }
      case E::object_end:
      case E::array_end:
        frames_.pop_back();
        element_done();
        break;
      case E::value:
        element_done();
        break;
    }
  }

 private:
  struct Frame {
    bool is_array;
    size_t index;
    std::string key;
    std::set<std::string> keys;
  };
  void element_done() {
    if (!frames_.empty() && frames_.back().is_array) ++frames_.back().index;
  }
  std::string path() const {
    std::string p;
    for (size_t i = 0; i + 1 < frames_.size(); ++i)
      p += "/" + (frames_[i].is_array ? std::to_string(frames_[i].index) : frames_[i].key);
    return p;
  }
  static std::string shown(const std::string& p) {
    if (p.empty()) return "/";
    return p.size() > 60 ? p.substr(0, 57) + "..." : p;
  }
  std::string file_;
  std::vector<Frame> frames_;
};

template <typename Json>
Json read_strict(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(path + ": is a directory, not a JSON file");
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  StrictJsonEvents events(path);
  try {
    return Json::parse(buffer.str(), [&](int depth, nlohmann::json::parse_event_t e, Json& v) {
      events.on(depth, e,
                e == nlohmann::json::parse_event_t::key ? &v.template get_ref<const std::string&>()
                                                        : nullptr);
      return true;
    });
  } catch (const typename Json::parse_error& e) {
    // e.what() is "[json.exception.parse_error.101] parse error at line L, column C: ..."
    std::string what = e.what();
    const auto pos = what.find("] ");
    what = pos == std::string::npos ? what : what.substr(pos + 2);
    if (what.size() > 200) what = what.substr(0, 197) + "...";
    throw InputError(path + ": malformed JSON: " + what);
  } catch (const typename Json::exception& e) {
    throw InputError(path + ": malformed JSON: " + std::string(e.what()));
  }
}

}  // namespace

nlohmann::json read_json_file(const std::string& path) {
  return read_strict<nlohmann::json>(path);
}

nlohmann::ordered_json read_ordered_json_file(const std::string& path) {
  return read_strict<nlohmann::ordered_json>(path);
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
