// Reading input files: whole, within the size cap, and JSON strictly (paths in messages, no
// deep nesting, no repeated keys). Declared in quadtune/io/files.hpp.
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "quadtune/io/files.hpp"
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
  return parse_strict<Json>(read_input_file(path), path);
}

}  // namespace

std::string read_input_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(path + ": is a directory, not an input file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open file");
  // Read in blocks up to one byte past the cap: a device or FIFO has no size to ask for.
  std::string text;
  char block[1 << 16];
  while (in) {
    in.read(block, sizeof block);
    text.append(block, static_cast<size_t>(in.gcount()));
    if (text.size() > kMaxInputBytes)
      throw InputError(path + ": larger than the " + std::to_string(kMaxInputBytes >> 20) +
                       " MiB input limit");
  }
  if (in.bad()) throw InputError(path + ": read failed");
  return text;
}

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

}  // namespace quadtune
