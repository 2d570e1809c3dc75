// K plants in the lanes of one ensemble plant: QuadrotorPlantT<Lanes<K>> carries each
// plant's parameters, mass profile and motor efficiencies in its own lane, so that one derivative
// evaluates all K.
//
//   std::array<QuadrotorPlant, kLaneWidth> plants = ...;
//   QuadrotorPlantT<EnsembleScalar> ensemble = pack_plants<kLaneWidth>(plants);
#pragma once

#include <array>
#include <span>
#include <stdexcept>

#include "quadtune/model/quadrotor.hpp"
#include "quadtune/simd/lane_math.hpp"

namespace quadtune {

// One mass profile per lane.
template <int K>
struct LaneMassProfile {
  std::array<MassProfile, K> lane{};
  Lanes<K> at(double t) const {
    Lanes<K> m;
    for (int i = 0; i < K; ++i) m.set(i, lane[i].at(t));
    return m;
  }
};
template <int K>
struct MassProfileOf<Lanes<K>> {
  using type = LaneMassProfile<K>;
};

// Plants 0 … n−1 (1 <= n <= K) into the lanes; lanes n … K−1 repeat the last plant (their
// results are to be ignored). Every plant must have the same rotor model (ideal or not, DC or
// first order) and rotor layout.
template <int K>
QuadrotorPlantT<Lanes<K>> pack_plants(std::span<const QuadrotorPlant> plants) {
  if (plants.empty() || plants.size() > static_cast<size_t>(K))
    throw std::invalid_argument("pack_plants: 1 to K plants");
  QuadrotorPlantT<Lanes<K>> out;
  out.ideal_rotors = plants[0].ideal_rotors;
  out.params.layout = plants[0].params.layout;
  out.params.motor.model = plants[0].params.motor.model;
  for (int i = 0; i < K; ++i) {
    const QuadrotorPlant& p = plants[std::min(static_cast<size_t>(i), plants.size() - 1)];
    if (p.ideal_rotors != out.ideal_rotors)
      throw std::invalid_argument("pack_plants: plants with ideal and modelled rotors");
    if (p.params.motor.model != out.params.motor.model ||
        p.params.layout.frame != out.params.layout.frame ||
        p.params.layout.roll != out.params.layout.roll ||
        p.params.layout.pitch != out.params.layout.pitch)
      throw std::invalid_argument("pack_plants: plants of different rotor models or layouts");
    // The parameters are read through a copy: for_each_parameter wants both sides mutable.
    VehicleParams v = p.params;
    for_each_parameter(out.params, v, [i](Lanes<K>& lanes, double x) { lanes.set(i, x); });
    out.mass.lane[i] = p.mass;
    for (int r = 0; r < 4; ++r) out.motor_efficiency[r].set(i, p.motor_efficiency[r]);
  }
  return out;
}

}  // namespace quadtune
