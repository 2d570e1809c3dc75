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
#if defined(__SSE2__)
#include <immintrin.h>  // MAXPD, MINPD
#endif
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>

#include "quadtune/scalar.hpp"

namespace quadtune {

#if defined(__AVX512F__)
inline constexpr int kLaneWidth = 8;
#elif defined(__AVX__)
inline constexpr int kLaneWidth = 4;
#else
inline constexpr int kLaneWidth = 2;
#endif

namespace lanes_detail {
// GCC vector types of K doubles and K 64-bit masks (the size must be a constant per type).
template <int K>
struct Vectors;
template <>
struct Vectors<2> {
  typedef double D __attribute__((vector_size(16)));
  typedef std::int64_t M __attribute__((vector_size(16)));
};
template <>
struct Vectors<4> {
  typedef double D __attribute__((vector_size(32)));
  typedef std::int64_t M __attribute__((vector_size(32)));
};
template <>
struct Vectors<8> {
  typedef double D __attribute__((vector_size(64)));
  typedef std::int64_t M __attribute__((vector_size(64)));
};

// The bits of a vector (of doubles or of masks): a & b, a | b, ~a & b, and the lanes' sign bits.
// With SSE2 alone (the portable build) a 16-byte vector takes the SSE2 logical instructions'
// intrinsics. Written as generic vector operations, GCC turns a | b of masks into `b ? -1 : a`
// and (a & m) | (b & ~m) into `m ? a : b`, and SSE2 has no 64-bit compare for the m != 0 these
// take: it lowered each lane by lane (a move to a general register, a test and a cmov), and the
// portable build's law ran 1.1x faster in two lanes than the scalar law, not 1.5x.
// The builtins behind the intrinsics are not rewritten so. kBitwise<K>: K lanes select, keep and
// zero by these (other widths by vector conditionals, which AVX and AVX-512 blend in one).
#if defined(__SSE2__) && !defined(__SSE4_1__)
#define QUADTUNE_SSE2_BITS 1
template <int K>
inline constexpr bool kBitwise = K == 2;
#else
template <int K>
inline constexpr bool kBitwise = false;
#endif
template <typename V>
struct BitsFor {  // V's bits as 64-bit integers
  typedef std::int64_t type __attribute__((vector_size(sizeof(V))));
};
template <typename V>
using BitsOf = typename BitsFor<V>::type;

template <typename V>
V and_bits(V a, V b) {
#if defined(QUADTUNE_SSE2_BITS)
  if constexpr (sizeof(V) == 16) return (V)_mm_and_pd((__m128d)a, (__m128d)b);
#endif
  return (V)((BitsOf<V>)a & (BitsOf<V>)b);
}
template <typename V>
V or_bits(V a, V b) {
#if defined(QUADTUNE_SSE2_BITS)
  if constexpr (sizeof(V) == 16) return (V)_mm_or_pd((__m128d)a, (__m128d)b);
#endif
  return (V)((BitsOf<V>)a | (BitsOf<V>)b);
}
template <typename V>
V and_not_bits(V a, V b) {  // ~a & b
#if defined(QUADTUNE_SSE2_BITS)
  if constexpr (sizeof(V) == 16) return (V)_mm_andnot_pd((__m128d)a, (__m128d)b);
#endif
  return (V)(~(BitsOf<V>)a & (BitsOf<V>)b);
}
// Bit i set when lane i's sign bit is (a mask lane true).
template <typename V>
unsigned sign_bits(V a) {
#if defined(QUADTUNE_SSE2_BITS)
  if constexpr (sizeof(V) == 16) return static_cast<unsigned>(_mm_movemask_pd((__m128d)a));
#endif
  unsigned bits = 0;
  for (int i = 0; i < static_cast<int>(sizeof(V) / 8); ++i)
    bits |= static_cast<unsigned>(((BitsOf<V>)a)[i] < 0) << i;
  return bits;
}
#undef QUADTUNE_SSE2_BITS
}  // namespace lanes_detail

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

// Transcendentals. With glibc's libmvec (QUADTUNE_LIBMVEC, set by CMake when it is found) sin,
// cos and asin take one vector call of the x86-64 vector function ABI; its results are within
// 4 ulp of libm's (glibc manual), so a lane may differ from the scalar run in the last bits.
// Without it, and for acos (rare: the tilt record), the scalar libm lane by lane.
#define QUADTUNE_LANEWISE(fn)                             \
  template <int K>                                        \
  Lanes<K> fn##_lanewise(const Lanes<K>& x) {             \
    Lanes<K> r;                                           \
    for (int i = 0; i < K; ++i) r.v[i] = std::fn(x.v[i]); \
    return r;                                             \
  }
QUADTUNE_LANEWISE(sin)
QUADTUNE_LANEWISE(cos)
QUADTUNE_LANEWISE(asin)
QUADTUNE_LANEWISE(acos)
#undef QUADTUNE_LANEWISE

#if defined(QUADTUNE_LIBMVEC) && defined(__x86_64__)
// libmvec's entry points for the build's vector width: b = SSE2 (2 lanes), c = AVX and d = AVX2
// (4), e = AVX-512 (8).
#if defined(__AVX512F__)
#define QUADTUNE_MVEC(fn) _ZGVeN8v_##fn
#elif defined(__AVX2__)
#define QUADTUNE_MVEC(fn) _ZGVdN4v_##fn
#elif defined(__AVX__)
#define QUADTUNE_MVEC(fn) _ZGVcN4v_##fn
#else
#define QUADTUNE_MVEC(fn) _ZGVbN2v_##fn
#endif
extern "C" {
EnsembleScalar::V QUADTUNE_MVEC(sin)(EnsembleScalar::V);
EnsembleScalar::V QUADTUNE_MVEC(cos)(EnsembleScalar::V);
EnsembleScalar::V QUADTUNE_MVEC(asin)(EnsembleScalar::V);
}
inline EnsembleScalar sin(const EnsembleScalar& x) {
  return EnsembleScalar(QUADTUNE_MVEC(sin)(x.v));
}
inline EnsembleScalar cos(const EnsembleScalar& x) {
  return EnsembleScalar(QUADTUNE_MVEC(cos)(x.v));
}
// Two lanes take libm's asin lane by lane: libmvec's SSE4 form measured slower than two libm
// calls (docs/benchmarks.md); its AVX2 and AVX-512 forms beat four and eight calls of libm's.
inline EnsembleScalar asin(const EnsembleScalar& x) {
#if defined(__AVX__)
  return EnsembleScalar(QUADTUNE_MVEC(asin)(x.v));
#else
  return asin_lanewise(x);
#endif
}
#undef QUADTUNE_MVEC
#else
inline EnsembleScalar sin(const EnsembleScalar& x) {
  return sin_lanewise(x);
}
inline EnsembleScalar cos(const EnsembleScalar& x) {
  return cos_lanewise(x);
}
inline EnsembleScalar asin(const EnsembleScalar& x) {
  return asin_lanewise(x);
}
#endif
inline EnsembleScalar acos(const EnsembleScalar& x) {
  return acos_lanewise(x);
}

// sin and cos of each lane: two vector calls. libmvec's sincos (whose vector-ABI form takes a
// vector of addresses per result) measured slower on the processors tried (docs/benchmarks.md).
inline void sin_cos(const EnsembleScalar& x, EnsembleScalar& s, EnsembleScalar& c) {
  s = sin(x);
  c = cos(x);
}

namespace lanes_detail {
// The lanes of `a` outside (−π, π] wrapped as wrap_angle(double) does it (fmod): out of line
// and cold, so that the common case inlines without a call (a call made the law save every
// live vector register around it).
template <int K>
[[gnu::noinline, gnu::cold]] Lanes<K> wrap_lanes_outside(Lanes<K> a, LaneMask<K> inside) {
  constexpr double kPi = 3.14159265358979323846;
  for (int i = 0; i < K; ++i) {
    if (inside[i]) continue;
    double w = std::fmod(a.v[i] + kPi, 2.0 * kPi);
    if (w <= 0.0) w += 2.0 * kPi;
    a.v[i] = w - kPi;
  }
  return a;
}
}  // namespace lanes_detail

// An angle wrapped to (−π, π], each lane as wrap_angle(double) does it.
template <int K>
[[gnu::always_inline]] inline Lanes<K> wrap_angle(const Lanes<K>& a) {
  constexpr double kPi = 3.14159265358979323846;
  const LaneMask<K> inside = a > Lanes<K>(-kPi) && a <= Lanes<K>(kPi);
  if (all_lanes(inside)) [[likely]]
    return a;
  return lanes_detail::wrap_lanes_outside(a, inside);
}

}  // namespace quadtune

namespace Eigen {
template <int K>
struct NumTraits<quadtune::Lanes<K>> : NumTraits<double> {
  using Real = quadtune::Lanes<K>;
  using NonInteger = quadtune::Lanes<K>;
  using Nested = quadtune::Lanes<K>;
  using Literal = quadtune::Lanes<K>;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = 1,
    AddCost = K,
    MulCost = K,
  };
  static Real epsilon() { return Real(std::numeric_limits<double>::epsilon()); }
  static Real dummy_precision() { return Real(1e-12); }
  static Real highest() { return Real(std::numeric_limits<double>::max()); }
  static Real lowest() { return Real(std::numeric_limits<double>::lowest()); }
};
}  // namespace Eigen
