// Which kernel flies a gradient (quadtune/tune/gradient_kernels.hpp): the portable build's own
// Jets, or one of the wider kernels of lib/isa_objects/ when the build has them
// (QUADTUNE_GRADIENT_KERNELS) and the processor has their instructions.
#include "quadtune/tune/gradient_kernels.hpp"

#include "../simd/isa_dispatch.hpp"
#include "gradient_flight.hpp"

#ifdef QUADTUNE_GRADIENT_KERNELS
extern "C" int quadtune_fly_gradient_x86_64_v3(const quadtune::GradientFlightRequest*,
                                               quadtune::GradientFlightResult*,
                                               std::uint64_t) noexcept;
extern "C" int quadtune_fly_gradient_x86_64_v4(const quadtune::GradientFlightRequest*,
                                               quadtune::GradientFlightResult*,
                                               std::uint64_t) noexcept;
#endif

namespace quadtune {
namespace {

using KernelEntry = int (*)(const GradientFlightRequest*, GradientFlightResult*,
                            std::uint64_t) noexcept;
using Kernel = IsaKernel<KernelEntry>;

// Fastest first; a null request checks the interface layout.
std::vector<Kernel> detect_kernels() {
  std::vector<Kernel> wider;
#ifdef QUADTUNE_GRADIENT_KERNELS
  wider = {{"x86-64-v4", 8, &quadtune_fly_gradient_x86_64_v4},
           {"x86-64-v3", 4, &quadtune_fly_gradient_x86_64_v3}};
#endif
  const std::uint64_t layout = gradient_interface_layout();
  return runnable_kernels(wider, Kernel{"portable", 0, nullptr},
                          [&](KernelEntry fly) { return fly(nullptr, nullptr, layout) == 0; });
}

const std::vector<Kernel>& kernels() {
  static const std::vector<Kernel> k = detect_kernels();
  return k;
}

// True when `k` flew the request; a wider kernel that refuses it (another interface layout) or
// throws leaves it to the portable one.
bool fly_in(const Kernel& k, const GradientFlightRequest& rq, GradientFlightResult& out) {
  if (!k.fly) {
    fly_gradient_case_portable(rq, out);
    return true;
  }
  return k.fly(&rq, &out, gradient_interface_layout()) == 0;
}

}  // namespace

std::vector<std::string> gradient_kernel_isas() {
  std::vector<std::string> out;
  for (const Kernel& k : kernels()) out.emplace_back(k.isa);
  return out;
}

std::string gradient_kernel_isa() {
  return kernels().front().isa;
}

void fly_gradient_case_portable(const GradientFlightRequest& rq, GradientFlightResult& out) {
  fly_gradient_case_in_law_jet(rq, out);
}

void fly_gradient_case(const GradientFlightRequest& rq, GradientFlightResult& out) {
  if (!fly_in(kernels().front(), rq, out)) fly_gradient_case_portable(rq, out);
}

bool fly_gradient_case_with(std::string_view isa, const GradientFlightRequest& rq,
                            GradientFlightResult& out) {
  for (const Kernel& k : kernels())
    if (isa == k.isa) return fly_in(k, rq, out);
  return false;
}

}  // namespace quadtune
