// An ensemble scalar: K doubles that fly K sampled plants in lockstep through one
// instruction stream. The plant, the controllers and the accumulator take it as they take double
// or a Jet; arithmetic is lane by lane in SIMD registers, a comparison gives a LaneMask, and
// branches become selects (select, cut_above, ...). Arithmetic, division and sqrt are the IEEE
// operations of a scalar run; sin, cos and asin come from glibc's libmvec (within 4 ulp of
// libm; two lanes take libm's asin), so a lane equals the scalar run of its plant to about 1e-14,
// not bit for bit.
//
//   Lanes<4> x(1.0);             // broadcast
//   Lanes<4> y = x * 2.0 + 1.0;  // lane by lane
//   LaneMask<4> big = y > 2.5;
//   y = select(big, y, Lanes<4>(0.0));
//
// kLaneWidth is the SIMD width of the build's target: 2 (SSE2, portable), 4 (AVX), 8 (AVX-512).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>

#include "quadtune/scalar.hpp"
#include "quadtune/simd/vector_bits.hpp"

namespace quadtune {

// Per-lane truth values: all bits set (true) or clear (false) in each 64-bit lane.
template <int K>
struct LaneMask {
  using V = typename lanes_detail::Vectors<K>::M;
  V m{};

  LaneMask() = default;
  explicit LaneMask(V x) : m(x) {}
  explicit LaneMask(bool b) : m(V{} - static_cast<std::int64_t>(b)) {}
  bool operator[](int i) const { return m[i] != 0; }
  void set(int i, bool b) { m[i] = -static_cast<std::int64_t>(b); }  // all bits or none

  friend LaneMask operator&&(const LaneMask& a, const LaneMask& b) {
    return LaneMask(lanes_detail::and_bits(a.m, b.m));
  }
  friend LaneMask operator||(const LaneMask& a, const LaneMask& b) {
    return LaneMask(lanes_detail::or_bits(a.m, b.m));
  }
  friend LaneMask operator!(const LaneMask& a) { return LaneMask(~a.m); }
  friend LaneMask either(const LaneMask& a, const LaneMask& b) { return a || b; }
};

template <int K>
struct Lanes {
  using V = typename lanes_detail::Vectors<K>::D;
  V v{};

  Lanes() = default;
  // Broadcast, as T(0.0) and mixed arithmetic need. x − (+0) is x for every x (−0 too, where
  // +0 + x would give +0), so the compiler emits the broadcast alone.
  Lanes(double x) : v(x - V{}) {}  // NOLINT
  explicit Lanes(V x) : v(x) {}
  double operator[](int i) const { return v[i]; }
  void set(int i, double x) { v[i] = x; }

  Lanes operator-() const { return Lanes(-v); }
  Lanes& operator+=(const Lanes& b) { return v += b.v, *this; }
  Lanes& operator-=(const Lanes& b) { return v -= b.v, *this; }
  Lanes& operator*=(const Lanes& b) { return v *= b.v, *this; }
  Lanes& operator/=(const Lanes& b) { return v /= b.v, *this; }
  // Hidden friends: a double operand converts (broadcasts), as in x * 2.0.
  friend Lanes operator+(const Lanes& a, const Lanes& b) { return Lanes(a.v + b.v); }
  friend Lanes operator-(const Lanes& a, const Lanes& b) { return Lanes(a.v - b.v); }
  friend Lanes operator*(const Lanes& a, const Lanes& b) { return Lanes(a.v * b.v); }
  friend Lanes operator/(const Lanes& a, const Lanes& b) { return Lanes(a.v / b.v); }
  friend LaneMask<K> operator<(const Lanes& a, const Lanes& b) { return LaneMask<K>(a.v < b.v); }
  friend LaneMask<K> operator>(const Lanes& a, const Lanes& b) { return LaneMask<K>(a.v > b.v); }
  friend LaneMask<K> operator<=(const Lanes& a, const Lanes& b) { return LaneMask<K>(a.v <= b.v); }
  friend LaneMask<K> operator>=(const Lanes& a, const Lanes& b) { return LaneMask<K>(a.v >= b.v); }
};

using EnsembleScalar = Lanes<kLaneWidth>;

template <int K>
Lanes<K> primal(const Lanes<K>& x) {
  return x;
}
template <int K>
double lane_value(const Lanes<K>& x, int lane) {
  return x[lane];
}
template <int K, typename F>
Lanes<K> lanewise_constant(const Lanes<K>& x, F f) {
  Lanes<K> out = x;
  for (int i = 0; i < K; ++i) out.set(i, f(x[i]));
  return out;
}
// Each lane of a where `when` holds, else of b (a mask lane is all ones or all zeros: with SSE2
// alone, (a & m) | (b & ~m)).
template <int K>
Lanes<K> select(const LaneMask<K>& when, const Lanes<K>& a, const Lanes<K>& b) {
  using namespace lanes_detail;
  if constexpr (kBitwise<K>) {
    const auto m = (typename Lanes<K>::V)when.m;
    return Lanes<K>(or_bits(and_bits(m, a.v), and_not_bits(m, b.v)));
  }
  return Lanes<K>(when.m ? a.v : b.v);
}
template <int K>
bool any_lane(const LaneMask<K>& m) {
  if constexpr (lanes_detail::kBitwise<K>) return lanes_detail::sign_bits(m.m) != 0;
  for (int i = 0; i < K; ++i)
    if (m.m[i]) return true;
  return false;
}
template <int K>
bool all_lanes(const LaneMask<K>& m) {
  if constexpr (lanes_detail::kBitwise<K>) return lanes_detail::sign_bits(m.m) == (1u << K) - 1;
  for (int i = 0; i < K; ++i)
    if (!m.m[i]) return false;
  return true;
}
// The scalar helpers of scalar.hpp, lane by lane (same results as std::min/max for each lane,
// NaN and signed zeros included): one MAXPD/MINPD where the build has it. MAXPD(b, a) is
// (b > a ? b : a), which is std::max(a, b) = (a < b ? b : a); MINPD(b, a) is std::min(a, b).
template <int K>
Lanes<K> max(const Lanes<K>& a, const Lanes<K>& b) {
#if defined(__SSE2__)
  if constexpr (K == 2) return Lanes<K>(_mm_max_pd(b.v, a.v));
#endif
#if defined(__AVX__)
  if constexpr (K == 4) return Lanes<K>(_mm256_max_pd(b.v, a.v));
#endif
#if defined(__AVX512F__)
  if constexpr (K == 8) return Lanes<K>(_mm512_max_pd(b.v, a.v));
#endif
  return select(a < b, b, a);
}
template <int K>
Lanes<K> min(const Lanes<K>& a, const Lanes<K>& b) {
#if defined(__SSE2__)
  if constexpr (K == 2) return Lanes<K>(_mm_min_pd(b.v, a.v));
#endif
#if defined(__AVX__)
  if constexpr (K == 4) return Lanes<K>(_mm256_min_pd(b.v, a.v));
#endif
#if defined(__AVX512F__)
  if constexpr (K == 8) return Lanes<K>(_mm512_min_pd(b.v, a.v));
#endif
  return select(b < a, b, a);
}
// The cut value as one MINPD (MAXPD), whose operand order gives select(a > hi, hi, a) for every
// a, NaN and signed zeros included; the comparison only marks `cut`, off the value's dependency
// chain (a select there put four dependent instructions on the allocation's path).
template <int K, typename L>
void cut_above(Lanes<K>& a, const L& hi, LaneMask<K>& cut) {
  const Lanes<K> h(hi);
  cut = cut || a > h;
  a = min(a, h);  // h < a ? h : a
}
template <int K, typename L>
void cut_below(Lanes<K>& a, const L& lo, LaneMask<K>& cut) {
  const Lanes<K> l(lo);
  cut = cut || a < l;
  a = max(a, l);  // l > a ? l : a
}
// |x| lane by lane: the sign bit cleared (as std::abs: −0 gives +0).
template <int K>
Lanes<K> abs_value(const Lanes<K>& x) {
  using M = typename lanes_detail::Vectors<K>::M;
  using V = typename Lanes<K>::V;
  return Lanes<K>((V)((M)x.v & std::numeric_limits<std::int64_t>::max()));
}
// max then min, as clamp_value of a double (a NaN passes through; lo <= hi).
template <int K>
Lanes<K> clamp_value(const Lanes<K>& x, const Lanes<K>& lo, const Lanes<K>& hi) {
  return min(max(x, lo), hi);
}
template <int K>
Lanes<K> clamp_value(const Lanes<K>& x, double lo, double hi) {
  return clamp_value(x, Lanes<K>(lo), Lanes<K>(hi));
}
template <int K>
Lanes<K> clamp_value(const Lanes<K>& x, double lo, const Lanes<K>& hi) {
  return clamp_value(x, Lanes<K>(lo), hi);
}
template <int K>
LaneMask<K> isfinite(const Lanes<K>& x) {
  const typename Lanes<K>::V d = x.v - x.v;  // 0 when finite, NaN for NaN and ±inf
  return LaneMask<K>(d == d);
}
template <int K>
Lanes<K> sqrt(const Lanes<K>& x) {
  Lanes<K> r;
  for (int i = 0; i < K; ++i) r.v[i] = __builtin_sqrt(x.v[i]);  // one vector sqrt at -O2
  return r;
}

// x where `when` holds, else +0: select(when, x, 0) as one AND of the mask (+0 is all bits
// clear), where the SSE2 select's form takes three instructions.
template <int K>
Lanes<K> keep_where(const LaneMask<K>& when, const Lanes<K>& x) {
  if constexpr (lanes_detail::kBitwise<K>)
    return Lanes<K>(lanes_detail::and_bits((typename Lanes<K>::V)when.m, x.v));
  return select(when, x, Lanes<K>(0.0));
}
// scalar.hpp's zero_where, positive_part and sqrt_of_positive for lanes, one logical instruction
// each on top of the comparison (the same bits as their select forms: a NaN or −0 gives +0).
template <int K>
void zero_where(Lanes<K>& x, const LaneMask<K>& when) {
  if constexpr (lanes_detail::kBitwise<K>)
    x = Lanes<K>(lanes_detail::and_not_bits((typename Lanes<K>::V)when.m, x.v));
  else
    x = select(when, Lanes<K>(0.0), x);
}
template <int K>
Lanes<K> positive_part(const Lanes<K>& x) {
  return keep_where(x > Lanes<K>(0.0), x);
}
template <int K>
Lanes<K> sqrt_of_positive(const Lanes<K>& x) {
  return keep_where(x > Lanes<K>(0.0), sqrt(x));
}

}  // namespace quadtune
