// The vector types behind the lanes (lanes.hpp) and the bit operations on them: the build's
// SIMD width, GCC vector types of K doubles and K 64-bit masks, and and/or/and-not/sign-bit
// helpers (with SSE2 alone, its logical instructions' intrinsics).
#pragma once

#if defined(__SSE2__)
#include <immintrin.h>  // MAXPD, MINPD and the SSE2 logical instructions
#endif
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

// The bits of a vector (of doubles or of masks): a & b, a | b, ~a & b, and the lanes' sign bits.
// With SSE2 alone (the portable build) a 16-byte vector takes the SSE2 logical instructions'
// intrinsics. Written as generic vector operations, GCC turns a | b of masks into `b ? -1 : a`
// and (a & m) | (b & ~m) into `m ? a : b`, and SSE2 has no 64-bit compare for the m != 0 these
// take: it lowered each lane by lane (a move to a general register, a test and a cmov), which
// cost the portable build's two lanes most of their gain over the scalar law.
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

}  // namespace quadtune
