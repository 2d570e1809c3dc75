// How the plant's derivative is written to memory, where the instruction set matters.
#pragma once

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

#include "quadtune/model/state.hpp"

namespace quadtune {

namespace simd {
// Rows 8–15 of a double state written again as one 512-bit store, in an AVX-512 build (else
// nothing). The compiler assembles a derivative's rows 8–11 and 12–15 in two 256-bit registers
// and stores them apart, but Eigen reads the state in 512-bit packets (an RK4 stage's x + h k),
// and a load that spans two stores cannot be forwarded from the store buffer: every stage
// stalled on it. Written whole from the two registers, it is forwarded; the compiler
// then drops the two narrower stores. The same values, so the same bits.
inline void store_upper_rows_whole(QuadState<double>& s) {
#if defined(__AVX512F__)
  double* upper = s.data() + 8;
  _mm512_storeu_pd(upper, _mm512_insertf64x4(_mm512_castpd256_pd512(_mm256_loadu_pd(upper)),
                                             _mm256_loadu_pd(upper + 4), 1));
#else
  (void)s;
#endif
}
}  // namespace simd

}  // namespace quadtune
