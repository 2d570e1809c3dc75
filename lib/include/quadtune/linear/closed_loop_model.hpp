// The closed loop of plant, rotor-speed loop and cascade PID linearized about hover, with loops
// broken where asked (SPEC §6). States: the 16 plant states, then the PID's six integrators
// ∫e of x, y, z (U1), roll (U2), pitch (U3), yaw (U4). For each open point k there is an input
// d_k (what the plant side receives there, as a deviation from trim) and an output y_k (what the
// controller computed there). The loop transfer at k with the others closed is
// L(s) = −(C (sI − A)⁻¹ B + D) of the model opened at k alone (loop_transfer()).
//
// The Jacobians are exact (ceres::Jet through plant, allocation, rotor loop and PID). The PID
// runs every dt, zero-order hold; the model is its continuous-time limit (ξ̇ = e).
//
//   ClosedLoopModel m = pid_closed_loop(thesis_vehicle(), plant, CascadePid::default_gains(),
//                                       {}, HoverPoint{}, {LoopPoint::kU2});
//   StateSpace L = loop_transfer(m);              // roll loop broken at U2
#pragma once

#include <string_view>
#include <vector>

#include "quadtune/control/laws/cascade_pid.hpp"
#include "quadtune/control/registry.hpp"
#include "quadtune/linear/hover_model.hpp"

namespace quadtune {

struct ClosedLoopModel {
  HoverTrim trim;
  StateSpace sys;
  std::vector<LoopPoint> open;
  double equilibrium_residual = 0.0;  // max |ẋ| at trim with the loops closed
};

// Loop names of the margins report: z (U1), roll (U2), pitch (U3), yaw (U4), x (ux), y (uy).
std::string_view loop_name(LoopPoint p);
std::string_view break_point_name(LoopPoint p);  // "U1" … "U4", "ux", "uy", "p_sp", … "vz_sp"
// The loops every law breaks: z, roll, pitch, yaw at the plant inputs, x, y at the outer loops'
// outputs.
inline constexpr LoopPoint kAllLoopPoints[6] = {LoopPoint::kU1, LoopPoint::kU2, LoopPoint::kU3,
                                                LoopPoint::kU4, LoopPoint::kUx, LoopPoint::kUy};
// Inside a cascade (laws with kInnerLoopPoints): the attitude loops broken at the rate
// set-points, the position loops at the velocity set-points.
inline constexpr LoopPoint kInnerLoopPoints[6] = {LoopPoint::kRateP, LoopPoint::kRateQ,
                                                  LoopPoint::kRateR, LoopPoint::kVx,
                                                  LoopPoint::kVy,    LoopPoint::kVz};
// Every point there is, for the operating values.
inline constexpr LoopPoint kEveryLoopPoint[kLoopPoints] = {
    LoopPoint::kU1,    LoopPoint::kU2, LoopPoint::kU3,    LoopPoint::kU4,
    LoopPoint::kUx,    LoopPoint::kUy, LoopPoint::kRateP, LoopPoint::kRateQ,
    LoopPoint::kRateR, LoopPoint::kVx, LoopPoint::kVy,    LoopPoint::kVz};
// The loops a controller's law breaks, in LoopPoint order: kAllLoopPoints, then
// kInnerLoopPoints for a law that has them.
std::vector<LoopPoint> law_loop_points(ControllerKind kind);

// The continuous-time closed loop of any quadrotor law (the registry builds it in
// ClosedLoopJet): plant states, then the law's continuous loop states (its loop_state_names()),
// exact Jacobians. `nominal` is the controller's model, `plant` the flown one; `gains` all of
// the law's, in its default_gains() order. The plant's sensing (plant.params.sensing: filters,
// lags, the motor delay) adds its states after the law's; the controller period [s] rounds the
// delay and sizes the estimate hold as a flight does (sim/sensed_law.hpp).
ClosedLoopModel continuous_closed_loop(const ControllerConfig& controller,
                                       const VehicleParams& nominal, const QuadrotorPlant& plant,
                                       const NamedGains& gains, const HoverPoint& at,
                                       const std::vector<LoopPoint>& open,
                                       double controller_period_s = 1e-3);

// The same for the cascade PID with these options.
ClosedLoopModel pid_closed_loop(const VehicleParams& nominal, const QuadrotorPlant& plant,
                                const NamedGains& gains, const CascadePidOptions& options,
                                const HoverPoint& at, const std::vector<LoopPoint>& open);

// Input and output names of the open points: "U2_injected", "U2_returned", ...
void name_loop_signals(StateSpace& s, const std::vector<LoopPoint>& open);

// −(the model's map from injections to returned signals): L(s) for negative feedback 1/(1 + L).
StateSpace loop_transfer(const ClosedLoopModel& m);

}  // namespace quadtune
