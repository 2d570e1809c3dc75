// The kernels the tuner's exact gradients can be flown in. A portable build carries,
// beside its own SSE2 Jets, the same gradient flight compiled for AVX2 (x86-64-v3) and for
// AVX-512 (x86-64-v4), and flies the widest one this processor runs: every kernel gives the same
// bits (each operation rounds as in the portable build; tests/gradient_kernel_test.cpp), only the
// SIMD width of a Jet's derivative vector differs.
#pragma once

#include <string>
#include <vector>

namespace quadtune {

// The kernels available on this processor in this build, fastest first; "portable" (the build's
// own instruction set) always last.
std::vector<std::string> gradient_kernel_isas();

// The kernel gradient flights use: the first of gradient_kernel_isas().
std::string gradient_kernel_isa();

}  // namespace quadtune
