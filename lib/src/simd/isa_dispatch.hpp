// The choice of per-ISA object (lib/isa_objects/) for a flight, shared by the gradient and the
// ensemble dispatchers (internal): the objects this processor can run, widest first, each kept
// only if it accepts this build's interface layout; the build's own code last, as the fallback.
#pragma once

#include <string_view>
#include <vector>

namespace quadtune {

// One way to fly: an instruction-set level, its SIMD width in doubles, and its entry (nullptr:
// the build's own code).
template <typename Entry>
struct IsaKernel {
  const char* isa;
  int lanes;
  Entry fly;
};

// Whether this processor (and its operating system: XCR0) runs `isa`. Only a build with the
// per-ISA objects asks (GCC: clang 14 knows no x86-64-vN feature strings).
inline bool processor_runs([[maybe_unused]] std::string_view isa) {
#if defined(QUADTUNE_GRADIENT_KERNELS)
  __builtin_cpu_init();
  if (isa == "x86-64-v4") return __builtin_cpu_supports("x86-64-v4");
  if (isa == "x86-64-v3") return __builtin_cpu_supports("x86-64-v3");
#endif
  return false;
}

// `wider` (widest first) filtered to what this processor runs and what `accepts` (the entry's
// layout check), then `own`.
template <typename Entry, typename Accepts>
std::vector<IsaKernel<Entry>> runnable_kernels(const std::vector<IsaKernel<Entry>>& wider,
                                               IsaKernel<Entry> own, Accepts&& accepts) {
  std::vector<IsaKernel<Entry>> out;
  for (const IsaKernel<Entry>& k : wider)
    if (processor_runs(k.isa) && accepts(k.fly)) out.push_back(k);
  out.push_back(own);
  return out;
}

}  // namespace quadtune
