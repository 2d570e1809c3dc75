// The 16-element state of the full model (SPEC §2) and its layout.
//
//   x y z | vx vy vz | phi theta psi | p q r | w1 w2 w3 w4
//   [m]     [m/s]      [rad]           [rad/s]  [rad/s]
// Positions and velocities are inertial (z up); p q r are body rates; w are rotor speeds.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string_view>

namespace quadtune {

inline constexpr int kStateSize = 16;
inline constexpr int kInputSize = 4;  // V1..V4 [V] (commanded ω [rad/s] with ideal rotors)

template <typename T>
using QuadState = Eigen::Matrix<T, kStateSize, 1>;
template <typename T>
using RotorVector = Eigen::Matrix<T, 4, 1>;  // one value per rotor
template <typename T>
using QuadInput = Eigen::Matrix<T, kInputSize, 1>;

// Indices into QuadState.
namespace idx {
inline constexpr int x = 0, y = 1, z = 2, vx = 3, vy = 4, vz = 5;
inline constexpr int phi = 6, theta = 7, psi = 8, p = 9, q = 10, r = 11;
inline constexpr int w1 = 12;  // w1..w4 are w1 + 0..3
}  // namespace idx

inline constexpr std::array<std::string_view, kStateSize> kStateNames = {
    "x", "y", "z", "vx", "vy", "vz", "phi", "theta", "psi", "p", "q", "r", "w1", "w2", "w3", "w4"};
inline constexpr std::array<std::string_view, kInputSize> kInputNames = {"V1", "V2", "V3", "V4"};

}  // namespace quadtune
