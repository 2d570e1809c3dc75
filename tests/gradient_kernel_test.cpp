// The gradient kernels (quadtune/tune/gradient_kernels.hpp): each kernel this
// processor runs flies the tuner's gradient flight of every quadrotor law to the same bits as
// the portable one — the value, the gradient of J, the constraint quantities and their
// gradients, the residuals and their Jacobian. Oracle: the portable kernel, the build's own
// Jets, which tests/tune_gain_test.cpp checks against central differences.
#include <catch2/catch.hpp>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "quadtune/control/registry.hpp"
#include "quadtune/reference/scenario.hpp"
#include "quadtune/tune/gradient_kernels.hpp"
#include "tune/gradient_flight.hpp"

using namespace quadtune;

namespace {

// The case flown in kernel `isa` with the first `free` gains free (all by default) and residuals
// every 50 steps.
std::unique_ptr<LeadingGainsFree> fly_with(const std::string& isa, const Mission& m,
                                           const ResidualLayout& layout,
                                           std::size_t free = SIZE_MAX) {
  static const CostWeights w;
  auto f = std::make_unique<LeadingGainsFree>(m, &layout, w, free);
  REQUIRE(fly_gradient_case_with(isa, f->request, f->result));
  return f;
}

// Bit for bit (a NaN equal to the same NaN).
bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (std::bit_cast<std::uint64_t>(a[k]) != std::bit_cast<std::uint64_t>(b[k])) return false;
  return true;
}

// Bit for bit without FMA contraction; to 1e-9 relative (of the larger, or absolute below 1e-9)
// with it.
bool same_or_near(const std::vector<double>& a, const std::vector<double>& b) {
#ifdef __FMA__
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (!(std::abs(a[k] - b[k]) <= 1e-9 * std::max({1.0, std::abs(a[k]), std::abs(b[k])})))
      return false;
  return true;
#else
  return same_bits(a, b);
#endif
}

}  // namespace

TEST_CASE("Every gradient kernel flies every law to the portable kernel's bits",
          "[tune][autodiff]") {
  const std::vector<std::string> isas = gradient_kernel_isas();
  REQUIRE(!isas.empty());
  CHECK(isas.back() == "portable");
  CHECK(gradient_kernel_isa() == isas.front());
#ifdef QUADTUNE_GRADIENT_KERNELS
  // A kernel is offered exactly when the processor has its instructions.
  __builtin_cpu_init();
  CHECK((std::find(isas.begin(), isas.end(), "x86-64-v3") != isas.end()) ==
        static_cast<bool>(__builtin_cpu_supports("x86-64-v3")));
  CHECK((std::find(isas.begin(), isas.end(), "x86-64-v4") != isas.end()) ==
        static_cast<bool>(__builtin_cpu_supports("x86-64-v4")));
#endif
  for (const LawEntry* law : quadrotor_laws()) {
    Mission m;
    m.controller.kind = law->controller;
    m.scenario = *builtin_scenario(std::string(law->showcase_scenario));
    m.scenario.duration_s = 10.0;  // the climb and the first turns of each
    ResidualLayout layout;
    layout.rows = 200;  // every 50 steps of 10 s at 1 kHz
    layout.per_row = 4;
    layout.position_scale = 1.0;
    layout.yaw_scale = 1.0;
    const auto portable_flight = fly_with("portable", m, layout);
    const LeadingGainsFree& portable = *portable_flight;
    INFO(law->showcase_scenario << ", law " << law->name);
    CHECK(!portable.result.status.failed);
    CHECK(std::any_of(portable.grad.begin(), portable.grad.end(),  // derivatives were carried
                      [](double d) { return d != 0.0; }));
    for (const std::string& isa : isas) {
      INFO("kernel " << isa);
      const auto flight = fly_with(isa, m, layout);
      const LeadingGainsFree& k = *flight;
      CHECK(k.result.status.steps == portable.result.status.steps);
      CHECK(k.result.status.failed == portable.result.status.failed);
      CHECK(std::bit_cast<std::uint64_t>(k.result.terms.position_itae) ==
            std::bit_cast<std::uint64_t>(portable.result.terms.position_itae));
      CHECK(std::bit_cast<std::uint64_t>(k.result.final_position_error_m) ==
            std::bit_cast<std::uint64_t>(portable.result.final_position_error_m));
      CHECK(same_bits(k.grad, portable.grad));
      CHECK(same_bits(k.q, portable.q));
      CHECK(same_bits(k.q_grad, portable.q_grad));
      CHECK(same_bits(k.r, portable.r));
      CHECK(same_bits(k.r_jac, portable.r_jac));
    }
  }
}

// A gradient of three free gains is flown in FewGainsJet (4 derivatives; 8 with AVX-512) rather
// than the law's 12 to 18: its derivatives have the bits of the same ones in the full flight,
// in every kernel (each derivative takes the same operations in a Jet of any width). Oracle: the
// portable full-width flight, itself checked against central differences (tune_gain_test.cpp).
// A build that contracts multiply-adds into FMAs (native, __FMA__) contracts them differently
// at different widths: there the derivatives agree to 1e-9 relative (measured: 3.8e-16 for J's
// gradient, 3e-12 for the smallest residual derivatives), not bit for bit, and so may the values
// (an AVX2 native build on an AMD Zen 1: the residuals and constraint quantities of the PID
// flight; bit-equal in the AVX-512 native build).
TEST_CASE("A gradient of a few free gains equals the full flight's, bit for bit",
          "[tune][autodiff]") {
  for (const LawEntry* law : quadrotor_laws()) {
    Mission m;
    m.controller.kind = law->controller;
    m.scenario = *builtin_scenario(std::string(law->showcase_scenario));
    m.scenario.duration_s = 10.0;
    ResidualLayout layout;
    layout.rows = 200;
    layout.position_scale = 1.0;
    layout.yaw_scale = 1.0;
    const auto full = fly_with("portable", m, layout);
    const std::size_t N = full->free.size(), n = 3, rows = full->r.size();
    REQUIRE(N >= 12);
    for (const std::string& isa : gradient_kernel_isas()) {
      INFO("law " << law->name << ", kernel " << isa);
      const auto few = fly_with(isa, m, layout, n);
      REQUIRE(few->free.size() == n);
      CHECK(same_or_near(few->r, full->r));
      CHECK(same_or_near(few->q, full->q));
      std::vector<double> grad, q_grad, r_jac;  // the full flight's columns of the n gains
      for (std::size_t j = 0; j < n; ++j) grad.push_back(full->grad[j]);
      for (int k = 0; k < kQuantities; ++k)
        for (std::size_t j = 0; j < n; ++j) q_grad.push_back(full->q_grad[k * N + j]);
      for (std::size_t k = 0; k < rows; ++k)
        for (std::size_t j = 0; j < n; ++j) r_jac.push_back(full->r_jac[k * N + j]);
      CHECK(same_or_near(few->grad, grad));
      CHECK(same_or_near(few->q_grad, q_grad));
      CHECK(same_or_near(few->r_jac, r_jac));
    }
  }
}
