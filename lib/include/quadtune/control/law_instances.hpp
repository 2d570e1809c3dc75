// The scalars a quadrotor law is compiled for, listed once. A law's source ends with
//
//   QUADTUNE_INSTANTIATE_QUADROTOR_LAW(CascadePidT)
//
// which emits the law and its QuadrotorLawT base in: its own GradientJet (the gradient of a
// cost in all its gains), FewGainsJet (a few free gains), EnsembleScalar (plants in SIMD lanes)
// and, in the portable library only, double (simulation) and ClosedLoopJet (linearization). The
// per-ISA objects (lib/isa_objects/) compile the same source for the gradient and ensemble
// flights alone.
#pragma once

#include "quadtune/autodiff.hpp"
#include "quadtune/control/quadrotor_law_impl.hpp"
#include "quadtune/simd/lane_math.hpp"

#define QUADTUNE_QUADROTOR_LAW_IN(Law, Scalar)       \
  template class QuadrotorLawT<Law<Scalar>, Scalar>; \
  template class Law<Scalar>;

#ifdef QUADTUNE_ISA_OBJECT
#define QUADTUNE_PORTABLE_LAW_INSTANCES(Law)
#else
#define QUADTUNE_PORTABLE_LAW_INSTANCES(Law) \
  QUADTUNE_QUADROTOR_LAW_IN(Law, double)     \
  QUADTUNE_QUADROTOR_LAW_IN(Law, ClosedLoopJet)
#endif

#define QUADTUNE_INSTANTIATE_QUADROTOR_LAW(Law)    \
  QUADTUNE_QUADROTOR_LAW_IN(Law, GradientJet<Law>) \
  QUADTUNE_QUADROTOR_LAW_IN(Law, FewGainsJet)      \
  QUADTUNE_QUADROTOR_LAW_IN(Law, EnsembleScalar)   \
  QUADTUNE_PORTABLE_LAW_INSTANCES(Law)
