// Attitude kinematics, SPEC §1: Z-Y-X Euler angles, R = Rz(ψ) Ry(θ) Rx(φ).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <numbers>

#include "quadtune/scalar.hpp"

namespace quadtune {

// The unit thrust axis in the inertial frame, and the Euler-angle rates (φ̇, θ̇, ψ̇) [rad/s]:
// aggregates, so that a Jet's components are built in place (an Eigen vector of Jets first
// builds each as zero, writing all its derivative parts, then copies the values in).
template <typename T>
struct ThrustDirectionT {
  T x, y, z;
};
template <typename T>
struct EulerRatesT {
  T phi, theta, psi;
};

// Sines and cosines of the Euler angles, computed once per evaluation.
template <typename T>
struct EulerTrig {
  T sphi, cphi, sth, cth, spsi, cpsi;
  // Roll and pitch only (ψ terms as for ψ = 0), for code that needs no yaw rotation.
  EulerTrig(const T& phi, const T& theta) {
    sin_cos(phi, sphi, cphi);
    sin_cos(theta, sth, cth);
    spsi = T(0.0);
    cpsi = T(1.0);
  }
  EulerTrig(const T& phi, const T& theta, const T& psi) : EulerTrig(phi, theta) {
    sin_cos(psi, spsi, cpsi);
  }
  // The trigonometry at angles (φ, θ, ψ) that lie the steps (dφ, dθ, dψ) from those of `at`
  // (an RK4 stage's attitude, from its step's): sin_cos_after_step (scalar.hpp) when every step
  // is at most kMaxAngleStepRad, else (in those lanes of an ensemble) sin_cos of the angles.
  EulerTrig(const EulerTrig& at, const T& phi, const T& theta, const T& psi, const T& dphi,
            const T& dtheta, const T& dpsi) {
    using std::max;
    sin_cos_after_step(phi, at.sphi, at.cphi, dphi, sphi, cphi);
    sin_cos_after_step(theta, at.sth, at.cth, dtheta, sth, cth);
    sin_cos_after_step(psi, at.spsi, at.cpsi, dpsi, spsi, cpsi);
    using R = PrimalOf<T>;
    const R largest =
        max(max(abs_value(primal(dphi)), abs_value(primal(dtheta))), abs_value(primal(dpsi)));
    const auto small = largest <= R(kMaxAngleStepRad);  // (a NaN step gives NaN either way)
    if (all_lanes(small)) return;
    const EulerTrig exact(phi, theta, psi);
    sphi = select(small, sphi, exact.sphi);
    cphi = select(small, cphi, exact.cphi);
    sth = select(small, sth, exact.sth);
    cth = select(small, cth, exact.cth);
    spsi = select(small, spsi, exact.spsi);
    cpsi = select(small, cpsi, exact.cpsi);
  }
  // Third column of R = Rz(ψ) Ry(θ) Rx(φ): the thrust direction (2.24 / 2.39).
  ThrustDirectionT<T> thrust_direction() const {
    return {cphi * sth * cpsi + sphi * spsi, cphi * sth * spsi - sphi * cpsi, cphi * cth};
  }
  // Euler-angle rates from body rates (2.11), with one division: sec θ once, tan θ = sin θ sec θ
  // (a division takes several multiplications' time, and the plant's and the controller's chains
  // wait on it).
  EulerRatesT<T> euler_rates(const T& p, const T& q, const T& r) const {
    const T sec = 1.0 / cth, tth = sth * sec;
    return {p + sphi * tth * q + cphi * tth * r, cphi * q - sphi * r, (sphi * q + cphi * r) * sec};
  }
};

// Third column of R: the thrust direction in the inertial frame (used in 2.24 / 2.39).
template <typename T>
Eigen::Matrix<T, 3, 1> thrust_direction(const T& phi, const T& theta, const T& psi) {
  using std::cos;
  using std::sin;
  const T cphi = cos(phi), sphi = sin(phi), cth = cos(theta), sth = sin(theta);
  const T cpsi = cos(psi), spsi = sin(psi);
  return {cphi * sth * cpsi + sphi * spsi, cphi * sth * spsi - sphi * cpsi, cphi * cth};
}

// Euler-angle rates from body rates (thesis 2.11):
//   φ̇ = p + sφ tθ q + cφ tθ r,  θ̇ = cφ q − sφ r,  ψ̇ = (sφ q + cφ r)/cθ.
template <typename T>
Eigen::Matrix<T, 3, 1> euler_rates(const T& phi, const T& theta, const T& p, const T& q,
                                   const T& r) {
  using std::cos;
  using std::sin;
  const T cphi = cos(phi), sphi = sin(phi), cth = cos(theta), tth = sin(theta) / cth;
  return {p + sphi * tth * q + cphi * tth * r, cphi * q - sphi * r, (sphi * q + cphi * r) / cth};
}

// An angle wrapped to (−π, π], for any scalar (the derivative passes through). The tests are on
// the real part, so that a Jet builds no constant.
template <typename T>
T wrap_angle(T a) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  while (primal(a) > kTwoPi / 2.0) a -= kTwoPi;
  while (primal(a) <= -kTwoPi / 2.0) a += kTwoPi;
  return a;
}

// An angle wrapped to (−π, π].
inline double wrap_angle(double a) {
  constexpr double kPi = std::numbers::pi;
  if (a > -kPi && a <= kPi) return a;  // the common case, without fmod
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a <= 0.0) a += 2.0 * kPi;
  return a - kPi;
}

}  // namespace quadtune
