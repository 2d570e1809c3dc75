// Scalar helpers that work for double and ceres::Jet alike (DESIGN principle 1).
//
// Physics code calls these instead of std:: functions so that one template serves both
// simulation (double) and exact differentiation (ceres::Jet). Math functions are found by
// argument-dependent lookup: `using std::sin; sin(x)` picks ceres::sin for a Jet.
#pragma once

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <utility>

namespace ceres {
template <typename T, int N>
struct Jet;
}

namespace quadtune {

template <typename T>
struct ScalarTraits {
  static double value(const T& x) { return static_cast<double>(x); }
};
template <typename T, int N>
struct ScalarTraits<ceres::Jet<T, N>> {
  static double value(const ceres::Jet<T, N>& x) { return static_cast<double>(x.a); }
};

// The real part of a scalar: x for double, x.a for a Jet.
template <typename T>
double value_of(const T& x) {
  return ScalarTraits<T>::value(x);
}

// The number comparisons act on: x for a double, the real part x.a for a Jet (its derivative
// parts never decide a branch), and every lane for an ensemble (lanes.hpp), where a comparison
// gives a lane mask instead of a bool.
inline double primal(double x) {
  return x;
}
template <typename T, int N>
T primal(const ceres::Jet<T, N>& x) {
  return x.a;
}

// What a comparison of T's primal values gives: bool, or a lane mask for an ensemble.
template <typename T>
using MaskOf = decltype(primal(std::declval<T>()) < 0.0);
// The primal type itself: double, or the ensemble's lanes.
template <typename T>
using PrimalOf = decltype(primal(std::declval<T>()));
// An ensemble's lanes (lanes.hpp): a primal type whose comparisons give lane masks.
template <typename T>
inline constexpr bool kIsEnsemble =
    std::is_same_v<T, PrimalOf<T>> && !std::is_same_v<MaskOf<T>, bool>;

// `when ? a : b`, lane by lane for an ensemble (both sides are evaluated).
template <typename T>
T select(bool when, const T& a, const T& b) {
  return when ? a : b;
}
// A ceres::Jet (of any width): the scalar whose values are costly to build and copy (all its
// derivative parts are written), so some hot paths take another form for it.
template <typename T>
inline constexpr bool kIsJet = false;
template <typename T, int N>
inline constexpr bool kIsJet<ceres::Jet<T, N>> = true;

// In-place and one-sided forms of select for the hot paths. For a Jet they build or copy a value
// only when it is taken (select builds both sides and returns a copy, and each Jet built or copied
// writes all its derivative parts); for a double or an ensemble they are select itself.
//
// x = 0 where `when` holds.
template <typename T, typename M>
void zero_where(T& x, const M& when) {
  if constexpr (kIsJet<T>) {
    if (when) x = T(0.0);
  } else {
    x = select(when, T(0.0), x);
  }
}
// dst = src where `when` holds.
template <typename T, typename M>
void assign_where(T& dst, const M& when, const T& src) {
  if constexpr (kIsJet<T>) {
    if (when) dst = src;
  } else {
    dst = select(when, src, dst);
  }
}
// x where x > 0, else 0 (a NaN gives 0).
template <typename T>
T positive_part(const T& x) {
  if constexpr (kIsJet<T>)
    return x.a > 0.0 ? x : T(0.0);
  else
    return select(x > T(0.0), x, T(0.0));
}
// sqrt(x) where x > 0, else exactly 0 (sqrt's slope is infinite at 0; a NaN gives 0).
template <typename T>
T sqrt_of_positive(const T& x) {
  using std::sqrt;
  if constexpr (kIsJet<T>)
    return x.a > 0.0 ? T(sqrt(x)) : T(0.0);
  else
    return select(x > T(0.0), T(sqrt(x)), T(0.0));
}
// a || b with both sides evaluated and no branch: for the comparisons it joins (no side
// effects) the same answer, without a jump per term. A lane mask's || is bitwise already
// (lanes.hpp).
inline bool either(bool a, bool b) {
  return a | b;
}
inline bool any_lane(bool b) {
  return b;
}
inline bool all_lanes(bool b) {
  return b;
}

// a = hi where a > hi (a = lo where a < lo), and `cut` notes that it happened. The ensemble's
// overloads (lanes.hpp) do it lane by lane.
template <typename T, typename L>
void cut_above(T& a, const L& hi, bool& cut) {
  if (a > hi) {
    a = T(hi);
    cut = true;
  }
}
template <typename T, typename L>
void cut_below(T& a, const L& lo, bool& cut) {
  if (a < lo) {
    a = T(lo);
    cut = true;
  }
}

// The real part of lane `lane`: of a double or Jet, its only lane (lanes.hpp has the ensemble's).
template <typename T>
double lane_value(const T& x, int /*lane*/) {
  return value_of(x);
}

// f of each lane's value of x, as a constant (no derivative): a parameter's derived quantity,
// e.g. a filter's step from its corner (lanes.hpp has the ensemble's).
template <typename T, typename F>
T lanewise_constant(const T& x, F f) {
  return T(f(value_of(x)));
}

// |x| with a derivative of sign(x) (0 at x = 0).
template <typename T>
T abs_value(const T& x) {
  return value_of(x) < 0.0 ? -x : x;
}
// For a double, one instruction (andpd; -0 gives +0). Declared before the templates below so
// that they call it.
inline double abs_value(double x) {
  return std::abs(x);
}

// x|x|: the sign-correct quadratic friction of SPEC §2 (smooth, derivative 2|x|).
template <typename T>
T signed_square(const T& x) {
  return x * abs_value(x);
}

template <typename T>
T clamp_value(const T& x, double lo, double hi) {
  if (value_of(x) < lo) return T(lo);
  if (value_of(x) > hi) return T(hi);
  return x;
}
// For a double the same values without branches: maxsd then minsd, in an operand order that
// passes a NaN through as above (lo <= hi).
inline double clamp_value(double x, double lo, double hi) {
  return std::min(std::max(x, lo), hi);
}

// sin x and cos x together: for a double the compiler fuses them into one sincos; for a Jet
// this evaluates the real part's sine and cosine once (ceres::sin and ceres::cos each take both).
inline void sin_cos(double x, double& s, double& c) {
  s = std::sin(x);
  c = std::cos(x);
}
template <typename T, int N>
void sin_cos(const ceres::Jet<T, N>& x, ceres::Jet<T, N>& s, ceres::Jet<T, N>& c) {
  using std::cos;
  using std::sin;
  const T sa = sin(x.a), ca = cos(x.a);
  s.a = sa;
  s.v = ca * x.v;
  c.a = ca;
  c.v = -sa * x.v;
}

// sin(a + d) and cos(a + d) from s0 = sin a and c0 = cos a: the angle-addition formulas with
// sin d and cos d − 1 from their Taylor series to d⁹ and d¹⁰. For |d| <= kMaxAngleStepRad the
// next terms are below 3e-20 relative, so the result is within a few ulp of libm's sine and
// cosine of a + d (tests/kinematics_test.cpp), for about thirty flops, a fraction of a sincos call.
// An RK4 stage's attitude lies such a step d = h·η̇ from the step's own (rk4.hpp, EulerTrig's
// stepping constructor, which takes sin_cos for larger steps). R: double, or an ensemble's lanes.
inline constexpr double kMaxAngleStepRad = 1.0 / 16.0;
template <typename R>
void sin_cos_after_step(const R& s0, const R& c0, const R& d, R& s, R& c) {
  const R d2 = d * d;
  const R sin_d =
      d *
      (1.0 + d2 * (-1.0 / 6.0 + d2 * (1.0 / 120.0 + d2 * (-1.0 / 5040.0 + d2 * (1.0 / 362880.0)))));
  const R cos_d_minus_1 =
      d2 * (-0.5 + d2 * (1.0 / 24.0 +
                         d2 * (-1.0 / 720.0 + d2 * (1.0 / 40320.0 + d2 * (-1.0 / 3628800.0)))));
  s = s0 + (s0 * cos_d_minus_1 + c0 * sin_d);
  c = c0 + (c0 * cos_d_minus_1 - s0 * sin_d);
}
// For a Jet angle a + d: the real parts as for a double, the derivative parts as sin_cos(Jet)
// makes them (of the angle's).
template <typename T, int N>
void sin_cos_after_step(const ceres::Jet<T, N>& angle, const ceres::Jet<T, N>& s0,
                        const ceres::Jet<T, N>& c0, const ceres::Jet<T, N>& d, ceres::Jet<T, N>& s,
                        ceres::Jet<T, N>& c) {
  T sa, ca;
  sin_cos_after_step(s0.a, c0.a, d.a, sa, ca);
  s.a = sa;
  s.v = ca * angle.v;
  c.a = ca;
  c.v = -sa * angle.v;
}
// The same call for a double or lanes (the angle itself is not needed).
template <typename R>
void sin_cos_after_step(const R&, const R& s0, const R& c0, const R& d, R& s, R& c) {
  sin_cos_after_step(s0, c0, d, s, c);
}

inline double sign_of(double x) {
  return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0);
}

}  // namespace quadtune
