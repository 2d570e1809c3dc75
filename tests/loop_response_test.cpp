// Issue 11, item 6: the Bode and Nyquist data the report draws come from lib/linear. Checked
// against closed forms of textbook loops.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "quadtune/linear/loop_response.hpp"
#include "quadtune/linear/margins.hpp"

using namespace quadtune;

TEST_CASE("Bode data of 1/(s³ + 2s² + s): -6.02 dB and -180° at 1 rad/s, -90° at low frequency",
          "[linear][response]") {
  // L(jω) = 1/(jω (1 + jω)²): |L| = 1/(ω (1 + ω²)), ∠L = −90° − 2 atan ω (closed form).
  const LoopResponse r =
      loop_response(from_transfer_function({1.0}, {1.0, 2.0, 1.0, 0.0}), 201, 1e-2, 1e2);
  REQUIRE(r.frequency_rad_s.size() == 201);
  CHECK(r.frequency_rad_s.front() == Approx(1e-2));
  CHECK(r.frequency_rad_s.back() == Approx(1e2));
  for (size_t i = 0; i < r.frequency_rad_s.size(); ++i) {
    const double w = r.frequency_rad_s[i];
    INFO("w = " << w);
    CHECK(r.magnitude_db[i] == Approx(-20.0 * std::log10(w * (1.0 + w * w))).margin(1e-9));
    CHECK(r.phase_deg[i] == Approx(-90.0 - 2.0 * std::atan(w) * 180.0 / std::numbers::pi)
                                .margin(1e-9));  // unwrapped: no jump at -180°
    CHECK(std::hypot(r.real[i], r.imag[i]) == Approx(1.0 / (w * (1.0 + w * w))).epsilon(1e-12));
  }
  // The grid has 1 rad/s at its middle point: L = -1/2 there (GM 6.02 dB, Nyquist at -0.5).
  CHECK(r.frequency_rad_s[100] == Approx(1.0).epsilon(1e-12));
  CHECK(r.magnitude_db[100] == Approx(-20.0 * std::log10(2.0)).epsilon(1e-9));
  CHECK(r.phase_deg[100] == Approx(-180.0).epsilon(1e-9));
  CHECK(r.real[100] == Approx(-0.5).epsilon(1e-9));
}

TEST_CASE("A sampled loop's response stops below the Nyquist frequency", "[linear][response]") {
  // L(z) = 0.5/(z - 1) with T = 0.01 s: an integrator; the grid ends at 0.999 π/T.
  StateSpace L;
  L.A = Eigen::MatrixXd::Constant(1, 1, 1.0);
  L.B = Eigen::MatrixXd::Constant(1, 1, 1.0);
  L.C = Eigen::MatrixXd::Constant(1, 1, 0.5);
  L.D = Eigen::MatrixXd::Zero(1, 1);
  L.sample_time_s = 0.01;
  const LoopResponse r = loop_response(L);
  CHECK(r.frequency_rad_s.back() == Approx(0.999 * std::numbers::pi / 0.01).epsilon(1e-12));
  // |0.5/(e^{jωT} - 1)| = 0.25 / |sin(ωT/2)|, at the first point.
  const double w = r.frequency_rad_s.front();
  CHECK(r.magnitude_db.front() ==
        Approx(20.0 * std::log10(0.25 / std::sin(w * 0.01 / 2.0))).epsilon(1e-9));
}
