// The gradient flight compiled for one wider instruction set: this file, the ensemble
// flight (ensemble_entry.cpp) and the three quadrotor laws' gradient and ensemble instantiations,
// built with -march=x86-64-v3 (AVX2, FMA) or -march=x86-64-v4 (AVX-512) and -ffp-contract=off,
// so that each operation rounds as in the portable build and only the packet width changes
// (Eigen: 4 or 8 doubles a register against SSE2's 2). lib/CMakeLists.txt links them into one
// relocatable object and makes every symbol but the two entries local: the Eigen, Ceres and
// standard-library code inlined here, compiled for that instruction set, can then never stand in
// for the portable build's copy of the same function. gradient_kernels.cpp calls the entry below
// only on a processor that has the instructions.
#include "../src/tune/gradient_flight.hpp"

#ifndef QUADTUNE_GRADIENT_ENTRY
#error "QUADTUNE_GRADIENT_ENTRY names the entry (lib/CMakeLists.txt)"
#endif

// 0: flown; 1: the caller's interface layout is not this object's; 2: the flight threw (the
// caller flies the portable kernel, which throws the same error where it can be reported).
// A null request only checks the layout.
extern "C" int QUADTUNE_GRADIENT_ENTRY(const quadtune::GradientFlightRequest* rq,
                                       quadtune::GradientFlightResult* out,
                                       std::uint64_t interface_layout) noexcept {
  using namespace quadtune;
  if (interface_layout != gradient_interface_layout()) return 1;
  if (!rq || !out) return 0;
  try {
    fly_gradient_case_in_law_jet(*rq, *out);
    return 0;
  } catch (...) {
    return 2;
  }
}
