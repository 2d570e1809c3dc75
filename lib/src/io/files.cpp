#include "quadtune/io/files.hpp"

#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstring>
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
Json parse_strict(const std::string& text, const std::string& path) {
  StrictJsonEvents events(path);
  try {
    return Json::parse(text, [&](int depth, nlohmann::json::parse_event_t e, Json& v) {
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
    std::string what = e.what();  // "[json.exception.out_of_range.406] number overflow ..."
    const auto pos = what.find("] ");
    what = pos == std::string::npos ? what : what.substr(pos + 2);
    throw InputError(path + ": malformed JSON: " + what.substr(0, 200));
  }
}

template <typename Json>
Json read_strict(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(path + ": is a directory, not a JSON file");
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return parse_strict<Json>(buffer.str(), path);
}

}  // namespace

nlohmann::json parse_json_text(const std::string& text, const std::string& name) {
  return parse_strict<nlohmann::json>(text, name);
}

nlohmann::ordered_json parse_ordered_json_text(const std::string& text, const std::string& name) {
  return parse_strict<nlohmann::ordered_json>(text, name);
}

nlohmann::json read_json_file(const std::string& path) {
  return read_strict<nlohmann::json>(path);
}

nlohmann::ordered_json read_ordered_json_file(const std::string& path) {
  return read_strict<nlohmann::ordered_json>(path);
}

namespace {

// The temporaries being staged, for remove_staged_outputs() in a signal handler: fixed
// storage, no allocation, plain loads and stores of lock-free atomics.
constexpr int kMaxStaged = 256;
constexpr size_t kMaxStagedPath = 4096;
char g_staged[kMaxStaged][kMaxStagedPath];
std::atomic<bool> g_staged_used[kMaxStaged];
std::atomic<unsigned> g_stage_counter{0};

}  // namespace

int track_temporary(const std::string& tmp) {
  if (tmp.size() >= kMaxStagedPath) return -1;
  for (int i = 0; i < kMaxStaged; ++i) {
    if (g_staged_used[i].load()) continue;
    std::memcpy(g_staged[i], tmp.c_str(), tmp.size() + 1);
    g_staged_used[i].store(true);
    return i;
  }
  return -1;
}

void untrack_temporary(int slot) {
  if (slot >= 0) g_staged_used[slot].store(false);
}

namespace {

// A short temporary name in the output's own directory (rename(2) stays atomic, and a valid
// 255-byte output name does not become an over-long temporary name).
std::string temporary_for(const std::string& path) {
  const std::filesystem::path p(path);
  const std::string name = ".qt-" + std::to_string(::getpid()) + "-" +
                           std::to_string(g_stage_counter.fetch_add(1)) + ".tmp";
  return (p.parent_path() / name).string();
}

std::string stage(const std::string& path, const std::string& content, int* slot) {
  const std::string tmp = temporary_for(path);
  *slot = track_temporary(tmp);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) {
      untrack_temporary(*slot);
      throw InputError(path + ": cannot open for writing");
    }
    out << content;
    out.flush();
    if (!out) {
      std::remove(tmp.c_str());
      untrack_temporary(*slot);
      throw InputError(path + ": write failed (disk full?)");
    }
  }
  return tmp;
}

}  // namespace

void remove_staged_outputs() noexcept {
  for (int i = 0; i < kMaxStaged; ++i)
    if (g_staged_used[i].load()) ::unlink(g_staged[i]);
}

void write_file_atomic(const std::string& path, const std::string& content) {
  AtomicOutputs out;
  out.add(path, content);
  out.commit();
}

void AtomicOutputs::add(const std::string& path, const std::string& content) {
  std::error_code ec;
  auto resolved = [](const std::string& p) {
    std::error_code e;
    return std::filesystem::weakly_canonical(std::filesystem::absolute(p, e), e);
  };
  const std::filesystem::path key = resolved(path);
  for (const auto& [other, unused] : pending_) {
    if (resolved(other) == key || other == path)
      throw InputError(path +
                       ": named twice as an output (two outputs would overwrite each "
                       "other; give them different names)");
  }
  if (std::filesystem::is_directory(path, ec))
    throw InputError(path + ": is a directory, not an output file");
  pending_.push_back({path, content});
}

void AtomicOutputs::commit() {
  for (const auto& [path, content] : pending_) {
    int slot = -1;
    const std::string tmp = stage(path, content, &slot);
    staged_.push_back({path, tmp, slot});
  }
  for (const Staged& s : staged_) {
    if (std::rename(s.tmp.c_str(), s.path.c_str()) != 0)
      throw InputError(s.path + ": cannot rename the staged file into place");
    untrack_temporary(s.slot);
  }
  staged_.clear();
  pending_.clear();
}

AtomicOutputs::~AtomicOutputs() {
  for (const Staged& s : staged_) {
    std::remove(s.tmp.c_str());
    untrack_temporary(s.slot);
  }
}

}  // namespace quadtune
