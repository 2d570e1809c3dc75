// Which kernel flies an ensemble (quadtune/sim/ensemble_mission.hpp): the build's own lanes, or
// one of the wider kernels of lib/isa_objects/ when the build has them
// (QUADTUNE_GRADIENT_KERNELS) and the processor has their instructions.
#include <algorithm>
#include <stdexcept>
#include <string>

#include "../simd/isa_dispatch.hpp"
#include "ensemble_request.hpp"

#ifdef QUADTUNE_GRADIENT_KERNELS
extern "C" int quadtune_fly_ensemble_x86_64_v3(const quadtune::EnsembleFlightRequest*,
                                               std::uint64_t) noexcept;
extern "C" int quadtune_fly_ensemble_x86_64_v4(const quadtune::EnsembleFlightRequest*,
                                               std::uint64_t) noexcept;
#endif

namespace quadtune {
namespace {

using KernelEntry = int (*)(const EnsembleFlightRequest*, std::uint64_t) noexcept;
using Kernel = IsaKernel<KernelEntry>;

// x86-64-v4 is AVX-512 (8 doubles a register), v3 AVX2 (4); a null request checks the layout.
std::vector<Kernel> detect_kernels() {
  std::vector<Kernel> wider;
#ifdef QUADTUNE_GRADIENT_KERNELS
  wider = {{"x86-64-v4", 8, &quadtune_fly_ensemble_x86_64_v4},
           {"x86-64-v3", 4, &quadtune_fly_ensemble_x86_64_v3}};
#endif
  const std::uint64_t layout = ensemble_interface_layout();
  return runnable_kernels(wider, Kernel{"portable", kLaneWidth, nullptr},
                          [&](KernelEntry fly) { return fly(nullptr, layout) == 0; });
}

const std::vector<Kernel>& kernels() {
  static const std::vector<Kernel> k = detect_kernels();
  return k;
}

const Kernel* find_kernel(std::string_view isa) {
  for (const Kernel& k : kernels())
    if (isa == k.isa) return &k;
  return nullptr;
}

// Flies rq in the build's own lanes, kLaneWidth missions an ensemble.
void fly_in_own_lanes(const EnsembleFlightRequest& rq) {
  for (size_t first = 0; first < rq.count; first += kLaneWidth)
    fly_ensemble_request({rq.missions + first, std::min<size_t>(kLaneWidth, rq.count - first),
                          rq.gains + first, rq.lanes + first});
}

// Flies missions[i] with gains[i] in `k`, k.lanes an ensemble; what a wider kernel refuses
// (another layout) or throws on goes to the build's own lanes, which throw the same error where
// it can be reported.
std::vector<LaneFlight> fly_in(const Kernel& k, std::span<const Mission* const> missions,
                               std::span<const NamedGains* const> gains) {
  if (missions.empty() || missions.size() > static_cast<size_t>(kEnsembleGroup))
    throw std::invalid_argument("fly_in_lanes: 1 to " + std::to_string(kEnsembleGroup) +
                                " missions");
  if (gains.size() != missions.size())
    throw std::invalid_argument("fly_in_lanes: one gain set per mission");
  std::vector<LaneFlight> out(missions.size());
  const size_t lanes = static_cast<size_t>(k.lanes);
  for (size_t first = 0; first < missions.size(); first += lanes) {
    const EnsembleFlightRequest rq{missions.data() + first,
                                   std::min(lanes, missions.size() - first), gains.data() + first,
                                   out.data() + first};
    if (!k.fly || k.fly(&rq, ensemble_interface_layout()) != 0) fly_in_own_lanes(rq);
  }
  return out;
}

// Every mission with the same gains.
std::vector<LaneFlight> fly_in(const Kernel& k, std::span<const Mission> missions,
                               const NamedGains& gains) {
  if (missions.size() > static_cast<size_t>(kEnsembleGroup))
    throw std::invalid_argument("fly_in_lanes: 1 to " + std::to_string(kEnsembleGroup) +
                                " missions");
  std::vector<const Mission*> m;
  for (const Mission& x : missions) m.push_back(&x);
  const std::vector<const NamedGains*> g(missions.size(), &gains);
  return fly_in(k, m, g);
}

}  // namespace

bool flies_in_lanes(const Mission& m, size_t count) {
  return count > 1 && m.scenario.kind == ScenarioKind::kQuadrotor &&
         m.simulation.integrator == Integrator::kRk4;
}

std::vector<std::string> ensemble_kernel_isas() {
  std::vector<std::string> out;
  for (const Kernel& k : kernels()) out.emplace_back(k.isa);
  return out;
}

int ensemble_lanes(std::string_view isa) {
  const Kernel* k = find_kernel(isa);
  return k ? k->lanes : 0;
}

int ensemble_lanes() {
  return kernels().front().lanes;
}

std::vector<LaneFlight> fly_in_lanes(std::span<const Mission> missions, const NamedGains& gains) {
  return fly_in(kernels().front(), missions, gains);
}

std::vector<LaneFlight> fly_in_lanes(std::span<const Mission* const> missions,
                                     std::span<const NamedGains* const> gains) {
  return fly_in(kernels().front(), missions, gains);
}

std::vector<LaneFlight> fly_in_lanes_with(std::string_view isa, std::span<const Mission> missions,
                                          const NamedGains& gains) {
  const Kernel* k = find_kernel(isa);
  if (!k) throw std::invalid_argument("fly_in_lanes_with: no ensemble kernel " + std::string(isa));
  return fly_in(*k, missions, gains);
}

std::vector<LaneFlight> fly_in_lanes_with(std::string_view isa,
                                          std::span<const Mission* const> missions,
                                          std::span<const NamedGains* const> gains) {
  const Kernel* k = find_kernel(isa);
  if (!k) throw std::invalid_argument("fly_in_lanes_with: no ensemble kernel " + std::string(isa));
  return fly_in(*k, missions, gains);
}

}  // namespace quadtune
