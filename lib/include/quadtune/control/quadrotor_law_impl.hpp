// The out-of-line member of QuadrotorLawT (quadrotor_controller.hpp): included by a law's own
// source only, after the law's control_law, so that the flattened form inlines it whole.
#pragma once

#include "quadtune/control/quadrotor_controller.hpp"

namespace quadtune {

template <typename Law, typename T>
QuadInput<T> QuadrotorLawT<Law, T>::control_law_flattened(const QuadState<T>& x, double dt,
                                                          const EulerTrig<T>& trig,
                                                          const QuadReferenceSample& r) {
  return law().control_law(x, dt, trig, r);
}

}  // namespace quadtune
