// The ensemble flight compiled for one wider instruction set, in the same object as
// the gradient flight (gradient_entry.cpp says how it is built and kept apart): kLaneWidth is 4
// here with -march=x86-64-v3 and 8 with x86-64-v4, and sin, cos and asin are libmvec's of that
// width. ensemble_kernels.cpp calls the entry only on a processor that has the instructions.
#include "../src/sim/ensemble_request.hpp"

#ifndef QUADTUNE_ENSEMBLE_ENTRY
#error "QUADTUNE_ENSEMBLE_ENTRY names the entry (lib/CMakeLists.txt)"
#endif

// 0: flown; 1: the caller's interface layout is not this object's; 2: the flight threw (the
// caller flies the portable lanes, which throw the same error where it can be reported).
// A null request only checks the layout.
extern "C" int QUADTUNE_ENSEMBLE_ENTRY(const quadtune::EnsembleFlightRequest* rq,
                                       std::uint64_t interface_layout) noexcept {
  using namespace quadtune;
  if (interface_layout != ensemble_interface_layout()) return 1;
  if (!rq) return 0;
  if (rq->count == 0 || rq->count > static_cast<std::size_t>(kLaneWidth)) return 2;
  try {
    fly_ensemble_request(*rq);
    return 0;
  } catch (...) {
    return 2;
  }
}
