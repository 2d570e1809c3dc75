// The one-sided and in-place forms of select (scalar.hpp: zero_where, assign_where,
// positive_part, sqrt_of_positive) against select itself, their definition, for a double, a Jet
// and an ensemble's lanes: the same real parts and derivative parts bit for bit, NaN and the
// signed zeros included. The Jet forms build only the side taken; what they give must
// not change.
#include <array>
#include <bit>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <limits>

#include "quadtune/autodiff.hpp"
#include "quadtune/model/kinematics.hpp"
#include "quadtune/scalar.hpp"
#include "quadtune/simd/lane_math.hpp"

using namespace quadtune;

namespace {

using Jet = ceres::Jet<double, 4>;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
const std::array<double, 9> kValues = {-2.5, -1e-300, -0.0, 0.0, 1e-300, 0.25, 4.0, kInf, kNaN};

// The same bits (so NaN equals NaN, and −0 differs from +0).
bool same(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}
bool same(const Jet& a, const Jet& b) {
  for (int i = 0; i < 4; ++i)
    if (!same(a.v[i], b.v[i])) return false;
  return same(a.a, b.a);
}

// Lanes x, y, x, y, ... (an ensemble of any width holds every pair in lanes 0 and 1).
EnsembleScalar alternating(double x, double y) {
  EnsembleScalar v;
  for (int i = 0; i < kLaneWidth; ++i) v.set(i, i % 2 == 0 ? x : y);
  return v;
}

// A Jet of value x with derivative parts that differ from one another (one of them −0).
Jet jet(double x) {
  Jet j(x);
  j.v << 1.5, -0.0, -3.0, 0.125;
  return j;
}

}  // namespace

TEST_CASE("zero_where and assign_where give what select gives for double Jet and lanes") {
  for (double x : kValues)
    for (double y : kValues)
      for (bool when : {false, true}) {
        double d = x;
        zero_where(d, when);
        CHECK(same(d, select(when, 0.0, x)));
        d = x;
        assign_where(d, when, y);
        CHECK(same(d, select(when, y, x)));

        Jet j = jet(x);
        zero_where(j, when);
        CHECK(same(j, select(when, Jet(0.0), jet(x))));
        j = jet(x);
        assign_where(j, when, jet(y));
        CHECK(same(j, select(when, jet(y), jet(x))));
      }
  // Lanes: lane i holds kValues[i % 9]; the mask is x < 0 lane by lane.
  EnsembleScalar a, b;
  for (int i = 0; i < kLaneWidth; ++i) {
    a.set(i, kValues[i % kValues.size()]);
    b.set(i, kValues[(i + 4) % kValues.size()]);
  }
  const auto mask = a < EnsembleScalar(0.0);
  EnsembleScalar z = a, w = a;
  zero_where(z, mask);
  assign_where(w, mask, b);
  for (int i = 0; i < kLaneWidth; ++i) {
    CHECK(same(z[i], mask[i] ? 0.0 : a[i]));
    CHECK(same(w[i], mask[i] ? b[i] : a[i]));
  }
}

TEST_CASE("positive_part and sqrt_of_positive give what select gives with NaN and signed zeros") {
  for (double x : kValues) {
    // select(x > 0, x, 0) and select(x > 0, sqrt x, 0): a NaN, −0 and +0 all give +0.
    CHECK(same(positive_part(x), select(x > 0.0, x, 0.0)));
    CHECK(same(sqrt_of_positive(x), select(x > 0.0, std::sqrt(x), 0.0)));
    CHECK(same(positive_part(jet(x)), select(x > 0.0, jet(x), Jet(0.0))));
    CHECK(same(sqrt_of_positive(jet(x)), select(x > 0.0, Jet(ceres::sqrt(jet(x))), Jet(0.0))));
  }
  // The reason for sqrt_of_positive: sqrt's slope is infinite at 0, and a rotor commanded to
  // rest must get an exact 0 with derivative 0, not NaN (0 times infinity).
  const Jet at_rest = sqrt_of_positive(jet(0.0));
  for (int i = 0; i < 4; ++i) CHECK(same(at_rest.v[i], 0.0));
  // d sqrt(x) = dx / (2 sqrt x): at x = 4, a quarter of each derivative part.
  const Jet four = sqrt_of_positive(jet(4.0));
  CHECK(four.a == 2.0);
  CHECK(four.v[0] == 1.5 / 4.0);
  CHECK(four.v[2] == -3.0 / 4.0);

  EnsembleScalar a;
  for (int i = 0; i < kLaneWidth; ++i) a.set(i, kValues[(i + 3) % kValues.size()]);
  const EnsembleScalar p = positive_part(a), r = sqrt_of_positive(a);
  for (int i = 0; i < kLaneWidth; ++i) {
    CHECK(same(p[i], positive_part(a[i])));
    CHECK(same(r[i], sqrt_of_positive(a[i])));
  }
}

// The lanes' own forms (lanes.hpp: the SSE2 build's logical-instruction select, keep_where,
// zero_where, positive_part, sqrt_of_positive and the joined masks), for every pair of the values
// in lanes 0 and 1 and every mask a comparison and its joins give: lane by lane, what the
// scalar forms give, bit for bit.
TEST_CASE("The lanes' select forms and mask joins give the scalar results for every value pair") {
  for (double x : kValues)
    for (double y : kValues) {
      const EnsembleScalar a = alternating(x, y), b = alternating(y, x);
      const auto negative = a < EnsembleScalar(0.0);
      const auto above = a > b;
      const auto joins = {negative,          above,     negative || above,
                          negative && above, !negative, negative || !above};
      int which = 0;
      for (const auto& m : joins) {
        const EnsembleScalar s = select(m, a, b), k = keep_where(m, a);
        EnsembleScalar z = a;
        zero_where(z, m);
        bool any = false, all = true;
        for (int i = 0; i < kLaneWidth; ++i) {
          const bool neg = a[i] < 0.0;
          const bool abv = a[i] > b[i];
          const bool want[] = {neg, abv, neg || abv, neg && abv, !neg, neg || !abv};
          CHECK(m[i] == want[which]);
          CHECK(same(s[i], want[which] ? a[i] : b[i]));
          CHECK(same(k[i], want[which] ? a[i] : 0.0));
          CHECK(same(z[i], want[which] ? 0.0 : a[i]));
          any = any || want[which];
          all = all && want[which];
        }
        CHECK(any_lane(m) == any);
        CHECK(all_lanes(m) == all);
        ++which;
      }
      const EnsembleScalar p = positive_part(a), r = sqrt_of_positive(a);
      for (int i = 0; i < kLaneWidth; ++i) {
        CHECK(same(p[i], positive_part(a[i])));
        CHECK(same(r[i], sqrt_of_positive(a[i])));
      }
    }
}

// cut_above and cut_below of the lanes (a MINPD or MAXPD and a comparison) against the scalar
// forms' branches (scalar.hpp), bit for bit, for every pair of values and both lane orders.
TEST_CASE("The lanes' cuts give the scalar cut value and flag for every value pair") {
  for (double x : kValues)
    for (double y : kValues) {
      const EnsembleScalar a = alternating(x, y), limit = alternating(y, x);
      EnsembleScalar above = a, below = a;
      LaneMask<kLaneWidth> cut_high(false), cut_low(false);
      cut_above(above, limit, cut_high);
      cut_below(below, limit, cut_low);
      for (int i = 0; i < kLaneWidth; ++i) {
        double want_above = a[i], want_below = a[i];
        bool want_high = false, want_low = false;
        cut_above(want_above, limit[i], want_high);
        cut_below(want_below, limit[i], want_low);
        CHECK(same(above[i], want_above));
        CHECK(same(below[i], want_below));
        CHECK(cut_high[i] == want_high);
        CHECK(cut_low[i] == want_low);
      }
    }
}

// The lanes' wrap_angle (inline when every lane is inside (−π, π], else the out-of-line fmod
// path) against wrap_angle(double) (kinematics.hpp), bit for bit, with one lane outside.
TEST_CASE("The lanes' wrap_angle gives the scalar wrapped angle in every lane") {
  constexpr double kPi = 3.14159265358979323846;
  const double angles[] = {0.0, -0.0, kPi, -kPi, 3.5, -3.5, 7.0, -20.0, 1e6, kInf, kNaN};
  for (double inside : {0.25, -3.0})
    for (double angle : angles)
      for (int lane = 0; lane < kLaneWidth; ++lane) {
        EnsembleScalar a(inside);
        a.set(lane, angle);
        const EnsembleScalar w = wrap_angle(a);
        for (int i = 0; i < kLaneWidth; ++i) CHECK(same(w[i], wrap_angle(a[i])));
      }
}
