// The ceres::Jet types quadtune instantiates its templates for.
#pragma once

#include <ceres/jet.h>

#include "quadtune/model/state.hpp"

namespace quadtune {

// Derivatives with respect to the 16 states and 4 inputs: linearization about a trim.
using LinearizationJet = ceres::Jet<double, kStateSize + kInputSize>;

// Derivatives with respect to the 18 gains of the cascade PID: gradients of a mission cost.
using PidGainJet = ceres::Jet<double, 18>;

}  // namespace quadtune
