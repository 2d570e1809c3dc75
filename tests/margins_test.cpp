// Issue 5: stability margins of textbook loops, each against its published value.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "quadtune/linear/margins.hpp"

using namespace quadtune;

namespace {
constexpr double kPi = std::numbers::pi;
}

TEST_CASE("Frequency response of a transfer function in state space", "[linear][margins]") {
  // L = 1/(s (s + 1)²) at ω = 1: 1/(j (1 + j)²) = 1/(j · 2j) = −1/2.
  const FrequencyResponse f(from_transfer_function({1.0}, {1.0, 2.0, 1.0, 0.0}));
  const std::complex<double> g = f.siso(1.0);
  CHECK(g.real() == Approx(-0.5).epsilon(1e-12));
  CHECK(g.imag() == Approx(0.0).margin(1e-12));
  // A proper, not strictly proper one: (s + 2)/(s + 1) at ω = 1: (2 + j)/(1 + j) = 1.5 − 0.5j.
  const std::complex<double> h = FrequencyResponse(from_transfer_function({1, 2}, {1, 1})).siso(1);
  CHECK(h.real() == Approx(1.5).epsilon(1e-12));
  CHECK(h.imag() == Approx(-0.5).epsilon(1e-12));
}

TEST_CASE("Margins of L = 1/(s³ + 2s² + s): GM 2 at 1 rad/s, PM 21.4° at 0.682 rad/s",
          "[linear][margins]") {
  // Ogata, Modern Control Engineering, 5th ed., ex. 7-19 style loop; exact values: the phase
  // crossover is at ω = 1 (L = −1/2, GM = 2 = 6.0206 dB); the gain crossover solves
  // ω²(ω² + 1)² = 1 → ω = 0.6823278, PM = 180 − 90 − 2·atan(ω) = 21.3864°.
  const LoopMargins m = loop_margins(from_transfer_function({1.0}, {1.0, 2.0, 1.0, 0.0}));
  REQUIRE(m.gain_margins.size() == 1);
  REQUIRE(m.phase_margins.size() == 1);
  CHECK(m.gain_margin_db == Approx(20.0 * std::log10(2.0)).epsilon(1e-3));
  CHECK(m.phase_crossover_rad_s == Approx(1.0).epsilon(1e-3));
  CHECK(m.gain_crossover_rad_s == Approx(0.6823278).epsilon(1e-3));
  CHECK(m.phase_margin_deg ==
        Approx(90.0 - 2.0 * std::atan(0.6823278) * 180.0 / kPi).epsilon(1e-3));
  CHECK(m.phase_margin_deg == Approx(21.386).epsilon(1e-3));
  CHECK(m.closed_loop_stable);
}

TEST_CASE("Margins of L = 24/(s³ + 6s² + 11s + 6): GM 2.5 at √11, PM 35.4° at 2.06 rad/s",
          "[linear][margins]") {
  // L = 24/((s+1)(s+2)(s+3)). Phase −180° where 11ω − ω³ = 0: ω = √11, |L| = 24/60 → GM 2.5
  // (7.9588 dB). |L| = 1 where (ω²+1)(ω²+4)(ω²+9) = 576 → ω = 2.0560; PM = 180 − Σ atan(ω/k)
  // = 35.38° (python-control's margin_test.py uses the same loop).
  const LoopMargins m = loop_margins(from_transfer_function({24.0}, {1.0, 6.0, 11.0, 6.0}));
  CHECK(m.gain_margin_db == Approx(20.0 * std::log10(2.5)).epsilon(1e-3));
  CHECK(m.phase_crossover_rad_s == Approx(std::sqrt(11.0)).epsilon(1e-3));
  double wc = 2.0;  // solve (ω²+1)(ω²+4)(ω²+9) = 576 by Newton for the oracle
  for (int k = 0; k < 50; ++k) {
    const double x = wc * wc, p = (x + 1) * (x + 4) * (x + 9) - 576.0;
    const double dp = ((x + 4) * (x + 9) + (x + 1) * (x + 9) + (x + 1) * (x + 4)) * 2.0 * wc;
    wc -= p / dp;
  }
  const double pm = 180.0 - (std::atan(wc) + std::atan(wc / 2) + std::atan(wc / 3)) * 180 / kPi;
  CHECK(m.gain_crossover_rad_s == Approx(wc).epsilon(1e-3));
  CHECK(wc == Approx(2.06).epsilon(2e-3));
  CHECK(m.phase_margin_deg == Approx(pm).epsilon(1e-3));
  CHECK(m.phase_margin_deg == Approx(35.4).epsilon(2e-3));
  // Delay margin: PM in radians over the crossover frequency.
  CHECK(m.delay_margin_s == Approx(pm * kPi / 180.0 / wc).epsilon(1e-3));
}

TEST_CASE("Delay and disk margins of an integrator loop L = k/s", "[linear][margins]") {
  // ẏ = −k y(t − τ) is stable exactly for k τ < π/2 (Hayes 1950; Niculescu, Delay Effects on
  // Stability, 2001): the delay margin of L = k/s is π/(2k). PM = 90° at ω = k, no phase
  // crossover (GM infinite). S − 1/2 = (s − k)/(2(s + k)) has modulus 1/2 at every frequency, so
  // the disk margin is α = 2: any gain in (0, ∞) and ±90° (Seiler et al. 2020, §"Examples").
  const double k = 4.0;
  const LoopMargins m = loop_margins(from_transfer_function({k}, {1.0, 0.0}));
  CHECK(m.gain_margins.empty());
  CHECK(std::isinf(m.gain_margin_db));
  CHECK(m.phase_margin_deg == Approx(90.0).epsilon(1e-6));
  CHECK(m.gain_crossover_rad_s == Approx(k).epsilon(1e-6));
  CHECK(m.delay_margin_s == Approx(kPi / (2.0 * k)).epsilon(1e-6));
  CHECK(m.disk.alpha == Approx(2.0).epsilon(1e-6));
  CHECK(m.disk.phase_deg == Approx(90.0).epsilon(1e-6));
}

TEST_CASE("The disk margin equals 1/max|S − 1/2| found by brute force", "[linear][margins]") {
  // Oracle: a dense independent sweep of |1/(1+L) − 1/2| on L's transfer function directly.
  const LoopMargins m = loop_margins(from_transfer_function({24.0}, {1.0, 6.0, 11.0, 6.0}));
  double worst = 0.0;
  for (int i = 0; i <= 200000; ++i) {
    const std::complex<double> s(0.0, 1e-3 * std::pow(10.0, 6.0 * i / 200000.0));
    const std::complex<double> L = 24.0 / (s * s * s + 6.0 * s * s + 11.0 * s + 6.0);
    worst = std::max(worst, std::abs(1.0 / (1.0 + L) - 0.5));
  }
  CHECK(m.disk.alpha == Approx(1.0 / worst).epsilon(1e-6));
  // Its guarantees: gain in [(2−α)/(2+α), (2+α)/(2−α)] within the classical GM of 2.5, and
  // phase ±2 atan(α/2) within the classical PM of 35.4°.
  CHECK(m.disk.gain_upper < 2.5);
  CHECK(m.disk.phase_deg < 35.4);
  CHECK(m.disk.gain_upper == Approx((2 + m.disk.alpha) / (2 - m.disk.alpha)));
}

TEST_CASE("Margins without the disk margin are the same crossings, bit for bit",
          "[linear][margins]") {
  // A tuner whose limits read no disk margin skips it (MarginOptions::disk_margin): the gain,
  // phase and delay margins come from the same sweep and refinement, so they keep their bits;
  // the disk margin keeps its default (α 0). L as above: GM 2.5, PM 35.4°.
  const StateSpace L = from_transfer_function({24.0}, {1.0, 6.0, 11.0, 6.0});
  MarginOptions no_disk;
  no_disk.disk_margin = false;
  const LoopMargins full = loop_margins(L), crossings = loop_margins(L, no_disk);
  CHECK(crossings.gain_margin_db == full.gain_margin_db);
  CHECK(crossings.phase_margin_deg == full.phase_margin_deg);
  CHECK(crossings.delay_margin_s == full.delay_margin_s);
  CHECK(crossings.gain_crossover_rad_s == full.gain_crossover_rad_s);
  CHECK(crossings.phase_crossover_rad_s == full.phase_crossover_rad_s);
  CHECK(full.gain_margin_db == Approx(20.0 * std::log10(2.5)).epsilon(1e-3));
  CHECK(full.disk.alpha > 0.0);
  CHECK(crossings.disk.alpha == 0.0);
}

TEST_CASE("An unstable loop is reported so, with no disk margin", "[linear][margins]") {
  // L = 100/((s+1)(s+2)(s+3)): |L(j√11)| = 100/60 > 1 at the phase crossover: GM < 0 dB and the
  // closed loop is unstable (Routh: 6·11 < 6 + 100).
  const LoopMargins m = loop_margins(from_transfer_function({100.0}, {1.0, 6.0, 11.0, 6.0}));
  CHECK_FALSE(m.closed_loop_stable);
  CHECK(m.gain_margin_db == Approx(20.0 * std::log10(60.0 / 100.0)).epsilon(1e-3));
  CHECK(m.phase_margin_deg < 0.0);
  CHECK(m.disk.alpha == 0.0);
}

TEST_CASE("Multi-loop disk margin of decoupled loops is the smallest loop's", "[linear][margins]") {
  // Two independent channels: the structured (diagonal) margin is the worse channel's α, and the
  // D-scaled bound is exact for a diagonal S.
  StateSpace a = from_transfer_function({24.0}, {1.0, 6.0, 11.0, 6.0});
  StateSpace b = from_transfer_function({2.0}, {1.0, 0.0});
  StateSpace L;
  L.A = Eigen::MatrixXd::Zero(4, 4);
  L.A.topLeftCorner(3, 3) = a.A;
  L.A.bottomRightCorner(1, 1) = b.A;
  L.B = Eigen::MatrixXd::Zero(4, 2);
  L.B.block(0, 0, 3, 1) = a.B;
  L.B.block(3, 1, 1, 1) = b.B;
  L.C = Eigen::MatrixXd::Zero(2, 4);
  L.C.block(0, 0, 1, 3) = a.C;
  L.C.block(1, 3, 1, 1) = b.C;
  L.D = Eigen::MatrixXd::Zero(2, 2);
  const DiskMargin d = multiloop_disk_margin(L);
  CHECK(d.alpha == Approx(std::min(loop_margins(a).disk.alpha, 2.0)).epsilon(1e-6));
}
