// An ensemble flight behind an interface of plain data that does not depend on the instruction
// set (internal), so that the same code compiled for AVX2 or AVX-512
// (lib/isa_objects/) can fly it in a portable build, as gradient_flight.hpp does for the
// gradients; ensemble_kernels.cpp picks the kernel at run time.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "../simd/kernel_layout.hpp"
#include "quadtune/control/registry.hpp"
#include "quadtune/sim/ensemble_flight.hpp"
#include "quadtune/sim/ensemble_mission.hpp"

namespace quadtune {

// What one ensemble flight needs; every pointer is the caller's, valid for the call.
// Lane i flies missions[i] with gains[i]: the missions share their law, reference, duration and
// options and differ in their plant; the gains may differ from lane to lane (candidates).
struct EnsembleFlightRequest {
  const Mission* const* missions = nullptr;  // count of them, 1 … the kernel's lanes
  std::size_t count = 0;                     //
  const NamedGains* const* gains = nullptr;  // count gain sets, each the law's gains
  LaneFlight* lanes = nullptr;               // count results, written by the flight
};

// A number that differs when the layout of what crosses the interface differs (other headers,
// another alignment): a kernel whose number is not the library's is not used.
inline std::uint64_t ensemble_interface_layout() {
  return layout_hash({sizeof(Mission), alignof(Mission), sizeof(Scenario), alignof(Scenario),
                      sizeof(VehicleParams), sizeof(ControllerConfig), sizeof(SimulationOptions),
                      sizeof(NamedGains), sizeof(QuadrotorMetrics), sizeof(CostTerms<double>),
                      sizeof(RunStatus), sizeof(LaneFlight), alignof(LaneFlight),
                      sizeof(EnsembleFlightRequest), sizeof(QuadrotorPlant),
                      alignof(QuadrotorPlant)});
}

// Flies the request in this build's ensemble scalar (kLaneWidth lanes): what the portable path
// and each kernel's entry fly.
inline void fly_ensemble_request(const EnsembleFlightRequest& rq) {
  std::vector<QuadrotorPlant> plants;
  for (std::size_t p = 0; p < rq.count; ++p) plants.push_back(mission_plant(*rq.missions[p]));
  const Mission& m0 = *rq.missions[0];
  const std::span<const NamedGains* const> gains(rq.gains, rq.count);
  with_ensemble_law(m0.controller, m0.vehicle, m0.scenario.reference, gains, [&](auto& law) {
    const EnsembleFlight f = fly_ensemble(plants, law, m0.scenario, m0.simulation);
    const CostTerms<EnsembleScalar> terms = f.acc.terms();
    for (std::size_t p = 0; p < rq.count; ++p) {
      const int lane = static_cast<int>(p);
      LaneFlight& out = rq.lanes[p];
      out.status = f.status[p];
      out.terms = lane_terms(terms, lane);
      out.final_position_error_m = lane_value(f.acc.last_position_error(), lane);
      out.metrics = f.acc.metrics(lane);
    }
  });
}

}  // namespace quadtune
