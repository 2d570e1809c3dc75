// The input an integrator hands to every stage of a step while the controller's output is held
// (zero-order hold).
#pragma once

namespace quadtune {

// What `plant` makes of input u for as long as it is held: plant.hold(u) if the plant has it
// (the quadrotor: the clamped voltages' rotor drive, QuadrotorPlantT::hold), else u.
template <typename Plant, typename Input>
auto held_input(const Plant& plant, const Input& u) {
  if constexpr (requires { plant.hold(u); })
    return plant.hold(u);
  else
    return u;
}

}  // namespace quadtune
