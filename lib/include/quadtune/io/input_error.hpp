// Bad user input, caught once at the edge (DESIGN principle 2): the message names the file, the
// JSON path and what was expected, e.g.
//   config.json: /vehicle/mass: expected a positive finite number, got -1
// Tools turn it into exit code 2.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>

namespace quadtune {

// Names and values a user typed are shown at most this long in a message (quoted_input); a
// whole message at most kMaxMessageChars, so a megabyte-long name never floods a terminal.
inline constexpr std::size_t kMaxQuotedChars = 60;
inline constexpr std::size_t kMaxMessageChars = 600;

// `text` in double quotes, cut to kMaxQuotedChars with "..." when longer.
inline std::string quoted_input(const std::string& text) {
  if (text.size() <= kMaxQuotedChars) return "\"" + text + "\"";
  return "\"" + text.substr(0, kMaxQuotedChars - 3) + "...\"";
}

class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(shortened(message)) {}

 private:
  static std::string shortened(const std::string& m) {
    return m.size() <= kMaxMessageChars ? m : m.substr(0, kMaxMessageChars - 3) + "...";
  }
};

}  // namespace quadtune
