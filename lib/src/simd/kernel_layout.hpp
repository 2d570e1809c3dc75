// The layout check of what crosses a kernel's interface (internal; the per-ISA objects of
// lib/isa_objects/): a number that differs when the sizes and alignments listed differ (a kernel
// built from other headers, or with another alignment, is then not used).
#pragma once

#include <cstddef>
#include <cstdint>
#include <initializer_list>

namespace quadtune {

inline std::uint64_t layout_hash(std::initializer_list<std::size_t> sizes_and_alignments) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a over the values
  for (std::size_t v : sizes_and_alignments) {
    h ^= v;
    h *= 1099511628211ull;
  }
  return h;
}

}  // namespace quadtune
