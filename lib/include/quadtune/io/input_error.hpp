// Bad user input, caught once at the edge (DESIGN principle 2): the message names the file, the
// JSON path and what was expected, e.g.
//   config.json: /vehicle/mass: expected a positive finite number, got -1
// Tools turn it into exit code 2.
#pragma once

#include <stdexcept>
#include <string>

namespace quadtune {

class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace quadtune
