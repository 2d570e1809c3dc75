// Whether a state is finite: the flights' test for a diverged run (FailureKind::kNonFinite).
#pragma once

#include <cmath>
#include <type_traits>

#include <Eigen/Core>
#if defined(__AVX512F__)
#include <immintrin.h>
#endif

namespace quadtune {

// x.allFinite(), and for a double state the same answer without a branch per row: x_i * 0 is
// ±0 for a finite x_i and NaN for ±inf or NaN, and a sum of ±0 with a NaN among them is NaN (a
// sum of zeros cannot overflow). A fixed, even number of rows is folded to half as many sums,
// each compared with itself (a NaN is unordered), with no horizontal sum. The quadrotor's 16
// rows in an AVX-512 build: one register of eight sums and one compare into a mask, one branch
// in all. RK4 tests the state it has just formed, in its registers (rk4.hpp).
template <typename State>
bool all_finite(const State& x) {
  constexpr int kRows = State::RowsAtCompileTime;
  if constexpr (std::is_same_v<typename State::Scalar, double> && kRows > 0 && kRows % 2 == 0) {
#if defined(__AVX512F__)
    if constexpr (kRows == 16 && requires { x.data(); }) {  // a state, not an expression
      const __m512d zero = _mm512_setzero_pd();
      const __m512d folded = _mm512_add_pd(_mm512_mul_pd(_mm512_loadu_pd(x.data()), zero),
                                           _mm512_mul_pd(_mm512_loadu_pd(x.data() + 8), zero));
      return _mm512_cmp_pd_mask(folded, folded, _CMP_UNORD_Q) == 0;
    }
#endif
    const Eigen::Array<double, kRows / 2, 1> folded =
        x.template head<kRows / 2>().array() * 0.0 + x.template tail<kRows / 2>().array() * 0.0;
    return (folded == folded).all();
  } else if constexpr (std::is_same_v<typename State::Scalar, double>) {
    return !std::isnan((x * 0.0).sum());
  } else {
    return x.allFinite();
  }
}

}  // namespace quadtune
