// The tuner's gradient flight of one case (internal): the mission flown in the Jet of its law's
// gradient, behind an interface of plain data that does not depend on the instruction set, so
// that the same code compiled for AVX2 or AVX-512 (lib/isa_objects/) can fly it in a
// portable build (gradient_kernels.cpp picks the kernel at run time).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include "../simd/kernel_layout.hpp"
#include "case_flight.hpp"
#include "quadtune/autodiff.hpp"

namespace quadtune {

// What one gradient flight needs. Every pointer is the caller's, valid for the call.
struct GradientFlightRequest {
  const Mission* mission = nullptr;        // its scenario already perturbed
  const double* gains = nullptr;           // all of the law's gains, in default_gains() order
  std::size_t gain_count = 0;              //
  const std::size_t* free = nullptr;       // the free gains, as indices into gains
  const double* dgain_dz = nullptr;        // d gain / d z of each free gain (the variable scale)
  std::size_t free_count = 0;              //
  const ResidualLayout* layout = nullptr;  // residuals sampled in flight when given
  const CostWeights* weights = nullptr;    //
};

// What it gives, into the caller's storage of the sizes named.
struct GradientFlightResult {
  RunStatus status;
  CostTerms<double> terms;               // the flight's values (the Jets' real parts)
  double final_position_error_m = 0.0;   //
  double* cost_gradient = nullptr;       // free_count: dJ/dz, 0 when the flight failed
  double* quantities = nullptr;          // kQuantities (case_flight.hpp)
  double* quantity_gradients = nullptr;  // kQuantities × free_count, row-major
  double* residuals = nullptr;           // layout->rows × layout->per_row, when layout
  double* residual_jacobian = nullptr;   // that many rows × free_count, when layout
};

// A number that differs when the layout of what crosses the interface differs (a build of other
// headers, or of another alignment): a kernel whose number is not the library's is not used.
inline std::uint64_t gradient_interface_layout() {
  return layout_hash({sizeof(Mission), alignof(Mission), sizeof(Scenario), alignof(Scenario),
                      sizeof(VehicleParams), sizeof(ControllerConfig), sizeof(SimulationOptions),
                      sizeof(ResidualLayout), sizeof(CostWeights), sizeof(CostTerms<double>),
                      sizeof(RunStatus), sizeof(GradientFlightRequest),
                      sizeof(GradientFlightResult), std::size_t{kQuantities}});
}

// Flies the request in Jet (FewGainsJet or the law's GradientJet, as with_gradient_jet picks for
// the free gains, of the build it is compiled in): every gain a Jet, the free ones carrying the
// derivative direction dg/dz.
template <typename Jet>
void fly_gradient_case_in(const GradientFlightRequest& rq, GradientFlightResult& out) {
  const std::size_t n = rq.free_count;
  if (n > static_cast<std::size_t>(Jet::DIMENSION))
    throw std::logic_error("GainProblem: more free gains than the law's gradient Jet holds");
  std::vector<Jet> gj(rq.gain_count);
  for (std::size_t k = 0; k < gj.size(); ++k) gj[k] = Jet(rq.gains[k]);
  for (std::size_t j = 0; j < n; ++j) gj[rq.free[j]].v[static_cast<int>(j)] = rq.dgain_dz[j];
  const CaseFlight<Jet> f = fly_case<Jet>(*rq.mission, std::span<const Jet>(gj), rq.layout);
  out.status = f.status;
  out.terms = lane_terms(f.terms, 0);  // real parts
  out.final_position_error_m = f.final_position_error_m.a;
  const Jet J = weighted_cost(f.terms, *rq.weights);
  for (std::size_t j = 0; j < n; ++j)
    out.cost_gradient[j] = f.status.failed ? 0.0 : J.v[static_cast<int>(j)];
  const auto q = flight_quantities(f);
  for (int k = 0; k < kQuantities; ++k) {
    out.quantities[k] = q[k].a;
    for (std::size_t j = 0; j < n; ++j)
      out.quantity_gradients[k * n + j] = q[k].v[static_cast<int>(j)];
  }
  if (rq.layout)
    for (std::size_t k = 0; k < f.residuals.size(); ++k) {
      out.residuals[k] = f.residuals[k].a;
      for (std::size_t j = 0; j < n; ++j)
        out.residual_jacobian[k * n + j] = f.residuals[k].v[static_cast<int>(j)];
    }
}

// The flight in the Jet that with_gradient_jet picks for the law and the free-gain count: what
// the portable path and each kernel's entry fly (every symbol of a kernel object is local but
// its entry, so its copy of this and of everything it calls stays its own).
inline void fly_gradient_case_in_law_jet(const GradientFlightRequest& rq,
                                         GradientFlightResult& out) {
  with_gradient_jet(
      rq.mission->controller.kind, rq.free_count,
      [&]<typename Jet>(std::type_identity<Jet>) { fly_gradient_case_in<Jet>(rq, out); });
}

// A mission's gradient flight at its gains with the first `free_count` of them free (all by
// default; dg/dz = 1), and the storage its result is written to (prefilled with -1): the tests'
// and the benchmarks' flight, where the tuner's comes from its variables (GainProblem::fly).
struct LeadingGainsFree {
  std::vector<double> values, dgain_dz;
  std::vector<std::size_t> free;
  std::vector<double> grad, q, q_grad, r, r_jac;
  GradientFlightRequest request;
  GradientFlightResult result;

  LeadingGainsFree(const Mission& m, const ResidualLayout* layout, const CostWeights& weights,
                   std::size_t free_count = SIZE_MAX) {
    const NamedGains g = mission_gains(m);
    const std::size_t n = std::min(free_count, g.size());
    const std::size_t rows = layout ? static_cast<std::size_t>(layout->rows * layout->per_row) : 0;
    for (std::size_t k = 0; k < g.size(); ++k) values.push_back(g.specs()[k].value);
    for (std::size_t k = 0; k < n; ++k) free.push_back(k);
    dgain_dz.assign(n, 1.0);
    grad.assign(n, -1.0);
    q.assign(kQuantities, -1.0);
    q_grad.assign(kQuantities * n, -1.0);
    r.assign(rows, -1.0);
    r_jac.assign(rows * n, -1.0);
    request = {&m, values.data(), values.size(), free.data(), dgain_dz.data(), n, layout, &weights};
    result.cost_gradient = grad.data();
    result.quantities = q.data();
    result.quantity_gradients = q_grad.data();
    result.residuals = r.data();
    result.residual_jacobian = r_jac.data();
  }
  LeadingGainsFree(const LeadingGainsFree&) = delete;  // request and result point into it
  LeadingGainsFree& operator=(const LeadingGainsFree&) = delete;
};

// The gradient flight in this build's own Jets (gradient_kernels.cpp).
void fly_gradient_case_portable(const GradientFlightRequest& rq, GradientFlightResult& out);

// The gradient flight in the fastest kernel this processor runs (gradient_kernels.cpp): a wider
// kernel's (lib/isa_objects/) when the build has it and the processor has its instructions,
// otherwise fly_gradient_case_portable. Every kernel gives the same bits (tested).
void fly_gradient_case(const GradientFlightRequest& rq, GradientFlightResult& out);

// The same in the kernel named (gradient_kernel_isas()); false when it is not available here.
bool fly_gradient_case_with(std::string_view isa, const GradientFlightRequest& rq,
                            GradientFlightResult& out);

}  // namespace quadtune
