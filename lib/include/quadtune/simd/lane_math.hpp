// Transcendentals, wrap_angle and Eigen's traits for the lanes (lanes.hpp): sin, cos and asin
// by glibc's libmvec where it is found, the rest lane by lane.
#pragma once

#include <cmath>

#include "quadtune/simd/lanes.hpp"

namespace quadtune {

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
