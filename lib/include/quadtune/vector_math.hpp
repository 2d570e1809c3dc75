// The build's SIMD width and its transcendentals (issue 15): sin, cos and asin of kLaneWidth
// doubles in one call of glibc's libmvec (the x86-64 vector function ABI), for the lanes of an
// ensemble (lanes.hpp) and for the doubles of a scalar flight alike. One function per element
// means an ensemble lane computes the very values the scalar flight of its plant does, and a
// scalar flight packs its Euler angles into one call (`sin_cos_packed`).
//
// libmvec's results are within 4 ulp of the exact value (glibc manual; libm's within 1), and
// they do not depend on the other elements of the vector. Without libmvec (QUADTUNE_LIBMVEC,
// set by CMake when it is found) every element takes libm's sin, cos, asin.
//
// kLaneWidth is the SIMD width of the build's target: 2 (SSE2, portable), 4 (AVX), 8 (AVX-512).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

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
}  // namespace lanes_detail

namespace vector_math {

using V = lanes_detail::Vectors<kLaneWidth>::D;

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
V QUADTUNE_MVEC(sin)(V);
V QUADTUNE_MVEC(cos)(V);
V QUADTUNE_MVEC(asin)(V);
}
inline V sin(V x) {
  return QUADTUNE_MVEC(sin)(x);
}
inline V cos(V x) {
  return QUADTUNE_MVEC(cos)(x);
}
inline V asin(V x) {
  return QUADTUNE_MVEC(asin)(x);
}
#undef QUADTUNE_MVEC
#else
#define QUADTUNE_ELEMENTWISE(fn)                               \
  inline V fn(V x) {                                           \
    for (int i = 0; i < kLaneWidth; ++i) x[i] = std::fn(x[i]); \
    return x;                                                  \
  }
QUADTUNE_ELEMENTWISE(sin)
QUADTUNE_ELEMENTWISE(cos)
QUADTUNE_ELEMENTWISE(asin)
#undef QUADTUNE_ELEMENTWISE
#endif

}  // namespace vector_math

// sin and cos of N doubles, kLaneWidth per vector call (the unused elements are 0).
template <std::size_t N>
void sin_cos_packed(const double (&x)[N], double (&s)[N], double (&c)[N]) {
  for (std::size_t first = 0; first < N; first += kLaneWidth) {
    vector_math::V v{};
    for (std::size_t i = first; i < N && i < first + kLaneWidth; ++i) v[i - first] = x[i];
    const vector_math::V vs = vector_math::sin(v), vc = vector_math::cos(v);
    for (std::size_t i = first; i < N && i < first + kLaneWidth; ++i) {
      s[i] = vs[i - first];
      c[i] = vc[i - first];
    }
  }
}

// cos a · cos b with both cosines from one vector call.
inline double cos_product_packed(double a, double b) {
  vector_math::V v{};
  v[0] = a;
  v[1] = b;
  const vector_math::V c = vector_math::cos(v);
  return c[0] * c[1];
}

// asin x, the element function the lanes use.
inline double asin_packed(double x) {
  vector_math::V v{};
  v[0] = x;
  return vector_math::asin(v)[0];
}

}  // namespace quadtune
