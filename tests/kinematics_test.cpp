// The attitude trigonometry an RK4 stage steps from its step's (scalar.hpp sin_cos_after_step,
// EulerTrig's stepping constructor, rk4.hpp) against libm, long double and the unstepped RK4.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "quadtune/autodiff.hpp"
#include "quadtune/model/kinematics.hpp"
#include "quadtune/model/quadrotor.hpp"
#include "quadtune/model/trim.hpp"
#include "quadtune/sim/rk4.hpp"
#include "quadtune/simd/lane_math.hpp"

using namespace quadtune;

TEST_CASE("Stepped sines and cosines equal long double sin(a + d) to 1 ulp", "[model][trig]") {
  // The oracle: sinl and cosl of a + d summed in long double (64-bit significand, so the sum
  // of two doubles within a factor 2^10 of each other is exact). Over a ∈ [−π, π] and every
  // step up to the bound kMaxAngleStepRad = 1/16, where the series' first omitted terms
  // (d¹¹/11!, d¹²/12!) are below 3e-20, the error stays within rounding: 1 ulp of 1 (libm of the
  // rounded sum a + d: 1.1 ulp).
  const double ulp1 = std::ldexp(1.0, -52);
  double worst = 0.0;
  for (int i = -200; i <= 200; ++i) {
    const double a = i * (std::numbers::pi / 200.0) * 0.999;
    for (int j = -64; j <= 64; ++j) {
      const double d = j * (kMaxAngleStepRad / 64.0) * (j % 2 ? 0.9973 : 1.0);
      double s, c;
      sin_cos_after_step(std::sin(a), std::cos(a), d, s, c);
      const long double sum = static_cast<long double>(a) + static_cast<long double>(d);
      worst = std::max({worst, std::abs(static_cast<double>(s - sinl(sum))),
                        std::abs(static_cast<double>(c - cosl(sum)))});
    }
  }
  CHECK(worst <= ulp1);
}

TEST_CASE("A Jet's stepped sine and cosine carry sin_cos's derivatives",
          "[model][trig][autodiff]") {
  // d/dg sin(a(g)) = cos a · a'(g): the derivative parts are the angle's scaled by the stepped
  // cosine and minus sine, which equal libm's to a few ulp (the case above).
  using J = ceres::Jet<double, 2>;
  const J base(0.3, 0), step(0.004, 1);
  J angle = base + step;
  angle.v[0] = 1.0;  // the angle depends on both parts
  J s0, c0, s, c, s_ref, c_ref;
  sin_cos(base, s0, c0);
  sin_cos_after_step(angle, s0, c0, step, s, c);
  sin_cos(angle, s_ref, c_ref);
  CHECK(s.a == Approx(s_ref.a).epsilon(1e-15));
  CHECK(c.a == Approx(c_ref.a).epsilon(1e-15));
  for (int k = 0; k < 2; ++k) {
    CHECK(s.v[k] == Approx(s_ref.v[k]).epsilon(1e-15));
    CHECK(c.v[k] == Approx(c_ref.v[k]).epsilon(1e-15));
  }
}

TEST_CASE("A stage's trigonometry falls back to sin_cos for a large step", "[model][trig]") {
  // Beyond kMaxAngleStepRad the series is not used: the values are EulerTrig's of the angles,
  // bit for bit; below it they are the series', also for the other two angles.
  const EulerTrig<double> at(0.2, -0.1, 1.0);
  const double big = 1.5 * kMaxAngleStepRad, small = 0.01;
  const EulerTrig<double> stepped(at, 0.2 + small, -0.1 + big, 1.0 + small, small, big, small);
  const EulerTrig<double> exact(0.2 + small, -0.1 + big, 1.0 + small);
  CHECK(stepped.sphi == exact.sphi);
  CHECK(stepped.cth == exact.cth);
  CHECK(stepped.spsi == exact.spsi);
  const EulerTrig<double> near(at, 0.2 + small, -0.1 - small, 1.0, small, -small, 0.0);
  double s, c;
  sin_cos_after_step(at.sth, at.cth, -small, s, c);
  CHECK(near.sth == s);
  CHECK(near.cth == c);
  CHECK(near.spsi == at.spsi);  // a zero step keeps the values
  CHECK(near.cpsi == at.cpsi);
}

TEST_CASE("An ensemble steps each lane as a double, and a large-step lane alone by sin_cos",
          "[model][trig][ensemble]") {
  // Lanes whose step is small take the series lane by lane (the same IEEE operations as a
  // double: equal bit for bit); a lane with a large step takes the vector sine and cosine of
  // its angle (libmvec, within 4 ulp of libm) and the others keep theirs.
  using L = EnsembleScalar;
  L phi0, theta0, psi0, dphi, dtheta, dpsi;
  for (int k = 0; k < kLaneWidth; ++k) {
    phi0.v[k] = 0.1 * k - 0.2;
    theta0.v[k] = -0.05 * k;
    psi0.v[k] = 0.7 + 0.3 * k;
    dphi.v[k] = 1e-3 * (k + 1);
    dtheta.v[k] = k == 1 ? 0.5 : -2e-3;  // lane 1: too large for the series
    dpsi.v[k] = 5e-4;
  }
  const EulerTrig<L> at(phi0, theta0, psi0);
  const EulerTrig<L> st(at, phi0 + dphi, theta0 + dtheta, psi0 + dpsi, dphi, dtheta, dpsi);
  for (int k = 0; k < kLaneWidth; ++k) {
    if (k == 1) {
      CHECK(st.sth[k] == Approx(std::sin(theta0[k] + dtheta[k])).epsilon(1e-15));
      CHECK(st.cphi[k] == Approx(std::cos(phi0[k] + dphi[k])).epsilon(1e-15));
      continue;
    }
    double s, c;
    sin_cos_after_step(at.sphi[k], at.cphi[k], dphi[k], s, c);
    CHECK(st.sphi[k] == s);
    CHECK(st.cphi[k] == c);
    sin_cos_after_step(at.sth[k], at.cth[k], dtheta[k], s, c);
    CHECK(st.sth[k] == s);
    CHECK(st.cth[k] == c);
  }
}

// The hover trim tumbling: tilted and yawed, with body rates of 2-5 rad/s, so that every RK4
// stage steps its angles by up to 5 mrad at 1 ms.
static QuadState<double> tumbling_state(const VehicleParams& v) {
  QuadState<double> x = hover_trim(v).state;
  x[idx::phi] = 0.4;
  x[idx::theta] = -0.3;
  x[idx::psi] = 2.0;
  x[idx::p] = 3.0;
  x[idx::q] = -2.0;
  x[idx::r] = 5.0;
  return x;
}

TEST_CASE("RK4 with stepped stage trigonometry follows RK4 with sin_cos at every stage",
          "[model][trig]") {
  // The oracle: the same RK4 step with the plant's own sincos at every stage (rk4_step without
  // the shared trigonometry). From a tumbling state (rates of 2-5 rad/s, so every stage steps
  // its angles by up to 5 mrad) the two stay within 1e-13 of each other over 2 s of flight,
  // six orders of magnitude below RK4's own truncation error at 1 ms.
  const VehicleParams v = thesis_vehicle();
  const QuadrotorPlant plant = QuadrotorPlant::nominal(v);
  QuadState<double> x = tumbling_state(v);
  QuadState<double> y = x;
  const QuadInput<double> u(6.0, 7.5, 6.2, 7.1);
  const double dt = 1e-3;
  double worst = 0.0;
  for (int k = 0; k < 2000; ++k) {
    x = rk4_step(plant, k * dt, x, u, dt, QuadrotorPlant::attitude_trig(x));
    y = rk4_step(plant, k * dt, y, u, dt);
    worst = std::max(worst, ((x - y).array() / (1.0 + y.array().abs())).abs().maxCoeff());
  }
  CHECK(worst < 1e-13);
  CHECK(worst > 0.0);  // the two paths do differ: the test compares two computations
}
