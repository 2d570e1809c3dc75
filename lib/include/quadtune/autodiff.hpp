// The ceres::Jet types quadtune instantiates its templates for.
#pragma once

#include <ceres/jet.h>

#include "quadtune/model/state.hpp"
#include "quadtune/simd/lane_math.hpp"

namespace quadtune {

// Derivatives with respect to the 16 states and 4 inputs: linearization about a trim.
using LinearizationJet = ceres::Jet<double, kStateSize + kInputSize>;

// Derivatives with respect to a law's `Gains` gains: the gradient of a mission cost
// (GradientJet below: cascade PID 18, backstepping 12, adaptive backstepping 16, px4 30). The width is
// Gains rounded up to a multiple of the build's SIMD width (the PID's: portable 18, AVX 20, AVX-512
// 24): Eigen vectorises a fixed-size vector with the widest packet that divides its size, so 18
// derivatives would take nine 2-wide operations even with AVX-512, and 24 take three 8-wide ones.
// The padding derivatives stay 0.
template <int Gains>
using GainJetOf = ceres::Jet<double, (Gains + kLaneWidth - 1) / kLaneWidth * kLaneWidth>;

// The Jet a law's gradient is flown in: one derivative per gain of Law (CascadePidT, ...).
template <template <typename> class Law>
using GradientJet = GainJetOf<Law<double>::kGains>;

// The Jet a gradient of at most its width in free gains is flown in, for every law — one loop's
// kp, ki and kd, say (`--free`): 4 derivatives rounded up to the SIMD width (portable and AVX2 4,
// AVX-512 8), where the law's GradientJet would carry 12 to 18 for nothing. Each derivative
// takes the same operations in a Jet of any width, so it has the same bits in either where
// multiply-adds are not contracted into FMAs (the portable build and its gradient kernels); a
// native build with FMA contracts differently at different widths, last bits apart
// (tests/gradient_kernel_test.cpp).
using FewGainsJet = GainJetOf<4>;

// Derivatives with respect to the closed loop of plant and law: 16 states, the law's
// continuous-time loop states (PID 6 integrators, backstepping 4 filter states, adaptive
// backstepping 12 filter and compensator states, px4 13) and up to 4 signals injected where
// loops are broken (linear/closed_loop_model.hpp); a model with more columns is built in passes.
using ClosedLoopJet = ceres::Jet<double, 32>;

}  // namespace quadtune
