// What quadtune-tune does when the user does not say: which thesis scenarios it trains
// on and validates on, and the limits the tuned gains must keep.
//
// Training set: `aerodrome` (steps in x, y, z: the set-point response), `helix` (smooth
// tracking of a moving reference) and `adaptive-yaw` (altitude steps and a yaw sine on a plant
// with Iy = 1.3 Ix and 3x Kfaz that the controller does not know). Together they exercise
// every loop, a step and a ramp-like reference, and a model error.
// Validation set: every thesis quadrotor scenario not trained on — with the default training
// set `helix-climb` (a climbing helix with 1 rad yaw pulses) and `adaptive-altitude` (a 20 m
// altitude step from a 60° initial tilt with a varying mass and 10x Kfdz): a reference and a
// disturbance the tuner never saw.
// Limits: peak tilt <= 35° on every training case (the commanded tilt limit of the PID, SPEC
// §4), and on every loop at hover PM >= 30° and |GM| >= 6 dB (the classic robustness floor of
// flight-control practice), on the worst plant.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "quadtune/control/named_gains.hpp"
#include "quadtune/reference/scenario.hpp"
#include "quadtune/tune/problem.hpp"

namespace quadtune {

inline constexpr double kDefaultTiltLimitDeg = 35.0;
inline constexpr double kDefaultPhaseMarginDeg = 30.0;
inline constexpr double kDefaultGainMarginDb = 6.0;

std::vector<std::string> default_training_scenarios();
// The thesis quadrotor scenarios whose names are not in `trained`.
std::vector<std::string> default_validation_scenarios(const std::vector<std::string>& trained);

// max_tilt_deg <= tilt_limit_deg (35, or the law's own tilt limit: tilt_limit_of),
// LOOP.phase_margin_deg >= 30 and LOOP.gain_margin_db >= 6 for every loop.
std::vector<ConstraintSpec> default_limits(double tilt_limit_deg = kDefaultTiltLimitDeg);

// The peak-tilt limit for gains g of a law: the value of its tilt-limit gain when it has one
// (a flight stack's configured envelope, px4's MPC_TILTMAX_AIR), else kDefaultTiltLimitDeg.
double tilt_limit_of(const NamedGains& g, std::string_view tilt_limit_gain);

// `limits` with each of `user`'s constraints added; a user constraint on the same quantity and
// in the same sense replaces the default one.
std::vector<ConstraintSpec> merge_constraints(const std::vector<ConstraintSpec>& limits,
                                              const std::vector<ConstraintSpec>& user);

}  // namespace quadtune
