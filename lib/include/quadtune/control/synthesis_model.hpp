// The small-angle synthesis model of the backstepping design (thesis 3.1, coefficients 3.17):
//   φ̈ = a1 θ̇ψ̇ + a2 φ̇|φ̇| + a3 θ̇ Ω̄ + b1 U2        ẍ = a9 ẋ + ux U1 / m
//   θ̈ = a4 φ̇ψ̇ + a5 θ̇|θ̇| + a6 φ̇ Ω̄ + b2 U3        ÿ = a10 ẏ + uy U1 / m
//   ψ̈ = a7 φ̇θ̇ + a8 ψ̇|ψ̇| + b3 U4                   z̈ = a11 ż − g + cφcθ U1 / m
// with the sign-correct friction x|x| and the arm length d in b1, b2 (SPEC §2, §4.2).
#pragma once

#include <array>

#include "quadtune/model/vehicle.hpp"

namespace quadtune {

// The 12-element synthesis state X = (φ, φ̇, θ, θ̇, ψ, ψ̇, x, ẋ, y, ẏ, z, ż) of (3.1).
template <typename T>
using SynthesisStateT = std::array<T, 12>;
using SynthesisState = SynthesisStateT<double>;

struct SynthesisModel {
  double a1, a2, a3, a4, a5, a6, a7, a8, a9, a10, a11;
  double b1, b2, b3;
  // 1/b1, 1/b2, 1/b3: a law that inverts the input gain multiplies by them rather than divides
  // (a division takes several multiplications' time).
  double inverse_b1, inverse_b2, inverse_b3;
  double mass;  // [kg]

  static SynthesisModel from(const VehicleParams& v) {
    SynthesisModel s{};
    s.a1 = (v.Iy - v.Iz) / v.Ix;
    s.a2 = -v.Kfax / v.Ix;
    s.a3 = -v.rotor_inertia / v.Ix;
    s.a4 = (v.Iz - v.Ix) / v.Iy;
    s.a5 = -v.Kfay / v.Iy;
    s.a6 = v.rotor_inertia / v.Iy;
    s.a7 = (v.Ix - v.Iy) / v.Iz;
    s.a8 = -v.Kfaz / v.Iz;
    s.a9 = -v.Kfdx / v.mass;
    s.a10 = -v.Kfdy / v.mass;
    s.a11 = -v.Kfdz / v.mass;
    s.b1 = v.arm_length / v.Ix;
    s.b2 = v.arm_length / v.Iy;
    s.b3 = 1.0 / v.Iz;
    s.inverse_b1 = v.Ix / v.arm_length;  // from the parameters: one rounding, not two
    s.inverse_b2 = v.Iy / v.arm_length;
    s.inverse_b3 = v.Iz;
    s.mass = v.mass;
    return s;
  }
};

// The backstepping step common to every channel (thesis 3.18–3.27). With tracking error
// e = x − xd and z = ẋ − ẋd + kA e, the commanded acceleration
//   ẍ = ẍd − e − kA (−kA e + z) − kB z
// gives ė = −kA e + z, ż = −e − kB z, so V = ½e² + ½z² has V̇ = −kA e² − kB z².
template <typename T>
struct BackstepResult {
  T acceleration;  // commanded ẍ [unit/s²]
  T z;             // the second error variable
};

template <typename T>
BackstepResult<T> backstep(const T& e, const T& e_rate, const T& accel_ref, const T& kA,
                           const T& kB) {
  const T z = e_rate + kA * e;
  return {accel_ref - e - kA * (-kA * e + z) - kB * z, z};
}

}  // namespace quadtune
