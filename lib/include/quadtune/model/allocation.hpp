// Control allocation (SPEC §2, thesis 2.41), for the thesis "+" layout
//
//   U1 = Kp Σ ωi²           collective thrust [N]
//   U2 = Kp (ω3² − ω1²)     roll force [N]  (roll torque d·U2)
//   U3 = Kp (ω4² − ω2²)     pitch force [N] (pitch torque d·U3)
//   U4 = C_D (ω1² − ω2² + ω3² − ω4²)   yaw torque [N m]
//
// and for any layout (RotorLayout, vehicle.hpp: the same virtual inputs from the rotors'
// positions and yaw signs).
//
// `virtual_inputs` is the forward map; `allocate` inverts it to squared rotor speeds within
// [0, ωmax²]. The prioritized inverse (default) keeps roll/pitch first, then collective thrust,
// and reduces yaw first, as PX4's and ArduPilot's mixers do; the naive inverse clamps each rotor
// on its own and reproduces the thesis. For a layout other than "+", roll and pitch are scaled
// down together (keeping the torque's direction) and the collective is one shift of every
// rotor: exact for layouts whose rotors share the collective and the yaw equally (X, "+", any
// symmetric one), an approximation for others.
#pragma once

#include <Eigen/Core>

#include "quadtune/model/state.hpp"
#include "quadtune/model/vehicle.hpp"
#include "quadtune/scalar.hpp"

namespace quadtune {

template <typename T>
struct VirtualInputs {
  T U1{0.0};  // [N]
  T U2{0.0};  // [N]
  T U3{0.0};  // [N]
  T U4{0.0};  // [N m]
};

enum class AllocationMode { kPrioritized, kNaiveClamp };

template <typename T>
struct AllocationResult {
  RotorVector<T> omega_squared;  // [rad^2/s^2], each in [0, ωmax²]
  MaskOf<T> limited{};           // true when the rotors could not deliver the demand
};

template <typename T>
VirtualInputs<T> virtual_inputs(const VehicleParams& v, const RotorVector<T>& omega) {
  const RotorVector<T> s = omega.cwiseProduct(omega);
  const double kp = v.lift_coefficient, cd = v.drag_coefficient;
  if (v.layout.frame == RotorFrame::kPlus)
    return {kp * (s[0] + s[1] + s[2] + s[3]), kp * (s[2] - s[0]), kp * (s[3] - s[1]),
            cd * (s[0] - s[1] + s[2] - s[3])};
  const RotorLayout& l = v.layout;
  const auto weigh = [&](const std::array<double, 4>& w) {
    return T(w[0] * s[0] + w[1] * s[1] + w[2] * s[2] + w[3] * s[3]);
  };
  return {kp * (s[0] + s[1] + s[2] + s[3]), kp * weigh(l.roll), kp * weigh(l.pitch),
          cd * weigh(l.yaw)};
}

// What one rotor's squared speed takes of each virtual input, the factors of (2.41) inverted:
// 1/(4 Kp) of U1, 1/(2 Kp) of U2 and U3, 1/(4 C_D) of U4 [rad^2/s^2 per N or N m]. A controller
// takes them once (RotorDriveT), so that a tick multiplies rather than divides.
// For another layout, share[i][k] is rotor i's ω² per unit of virtual input k (the inverse of
// the forward map; U1 … U4 in order).
struct AllocationFactors {
  double collective, roll_pitch, yaw;
  RotorFrame frame = RotorFrame::kPlus;
  std::array<std::array<double, 4>, 4> share{};
  std::array<double, 4> yaw_sign{};
  double yaw_share = 0.0;  // the mean |share[i][3]|: each rotor's ω² per N m of U4
  explicit AllocationFactors(const VehicleParams& v);
};

// Out of line: the "+" layout's inverse is the hot path every thesis flight takes.
template <typename T>
[[gnu::noinline]] AllocationResult<T> allocate_any_layout(const AllocationFactors& f,
                                                          const VirtualInputs<T>& u,
                                                          double max_omega_sq, AllocationMode mode);

// Inverse of (2.41) with rotor limits, for the thesis "+" layout (allocate_for picks the layout's
// inverse). max_omega_sq is ωmax² [rad^2/s^2].
template <typename T>
AllocationResult<T> allocate(const AllocationFactors& f, const VirtualInputs<T>& u,
                             double max_omega_sq, AllocationMode mode) {
  using std::max;
  using std::min;
  // Constants stay double (a Jet op with a double costs less).
  const double smax = max_omega_sq;
  // Per-rotor parts of the demand, in ω² units: collective c, roll r, pitch p, yaw y.
  T c = u.U1 * f.collective;
  T r = u.U2 * f.roll_pitch;
  T p = u.U3 * f.roll_pitch;
  T y = u.U4 * f.yaw;
  AllocationResult<T> out;
  if (mode == AllocationMode::kNaiveClamp) {
    RotorVector<T> s(c - r + y, c - p - y, c + r + y, c + p - y);
    for (int i = 0; i < 4; ++i) {
      out.limited = out.limited || s[i] < T(0.0) || s[i] > T(smax);
      s[i] = min(max(s[i], T(0.0)), T(smax));
    }
    out.omega_squared = s;
    return out;
  }
  // 1. Roll and pitch: at most half the rotor range each way.
  const double half = smax / 2.0;
  cut_above(r, half, out.limited);
  cut_below(r, -half, out.limited);
  cut_above(p, half, out.limited);
  cut_below(p, -half, out.limited);
  // 2. Collective: move it so that every rotor stays in range with the roll/pitch demand.
  const T rp = max(abs_value(r), abs_value(p));
  cut_below(c, rp, out.limited);
  cut_above(c, T(smax - rp), out.limited);
  // 3. Yaw: whatever headroom is left. y adds to rotors 1, 3 and subtracts from 2, 4.
  const T s1 = c - r, s3 = c + r, s2 = c - p, s4 = c + p;
  const T up = min(smax - max(s1, s3), min(s2, s4));    // largest positive y
  const T down = min(min(s1, s3), smax - max(s2, s4));  // largest negative |y|
  cut_above(y, up, out.limited);
  cut_below(y, T(-down), out.limited);
  out.omega_squared = RotorVector<T>(s1 + y, s2 - y, s3 + y, s4 - y);
  return out;
}

template <typename T>
[[gnu::noinline]] AllocationResult<T> allocate_any_layout(const AllocationFactors& f,
                                                          const VirtualInputs<T>& u,
                                                          double max_omega_sq,
                                                          AllocationMode mode) {
  using std::max;
  using std::min;
  const double smax = max_omega_sq;
  AllocationResult<T> out;
  // Each rotor's share of the collective c, of roll and pitch together rp, and of yaw y [rad²/s²].
  std::array<T, 4> c, rp;
  for (int i = 0; i < 4; ++i) {
    c[i] = u.U1 * f.share[i][0];
    rp[i] = u.U2 * f.share[i][1] + u.U3 * f.share[i][2];
  }
  if (mode == AllocationMode::kNaiveClamp) {
    for (int i = 0; i < 4; ++i) {
      T s = c[i] + rp[i] + u.U4 * f.share[i][3];
      out.limited = out.limited || s < T(0.0) || s > T(smax);
      out.omega_squared[i] = min(max(s, T(0.0)), T(smax));
    }
    return out;
  }
  // 1. Roll and pitch, scaled down together until their spread across the rotors fits.
  const T hi = max(max(rp[0], rp[1]), max(rp[2], rp[3]));
  const T lo = min(min(rp[0], rp[1]), min(rp[2], rp[3]));
  T scale(1.0);
  cut_above(scale, T(smax / max(T(hi - lo), T(1e-300))), out.limited);
  // 2. Collective: one shift of every rotor into [0, ωmax²] with the roll/pitch demand.
  std::array<T, 4> s;
  for (int i = 0; i < 4; ++i) s[i] = c[i] + scale * rp[i];
  T shift(0.0);
  cut_below(shift, T(-min(min(s[0], s[1]), min(s[2], s[3]))), out.limited);
  cut_above(shift, T(smax - max(max(s[0], s[1]), max(s[2], s[3]))), out.limited);
  for (int i = 0; i < 4; ++i) s[i] = s[i] + shift;
  // 3. Yaw: whatever headroom is left, y = s_i Y on rotor i.
  T up(smax), down(smax);  // the largest positive and negative Y the rotors allow
  for (int i = 0; i < 4; ++i) {
    if (f.yaw_sign[i] > 0.0) {
      up = min(up, T(smax - s[i]));
      down = min(down, s[i]);
    } else {
      up = min(up, s[i]);
      down = min(down, T(smax - s[i]));
    }
  }
  T y = u.U4 * f.yaw_share;
  cut_above(y, up, out.limited);
  cut_below(y, T(-down), out.limited);
  for (int i = 0; i < 4; ++i) out.omega_squared[i] = s[i] + f.yaw_sign[i] * y;
  return out;
}

// The inverse for f's layout: the "+" one, or any other's. The choice is made here, outside
// both, so that the "+" inverse the thesis flies stays a function with no call in it.
template <typename T>
AllocationResult<T> allocate_for(const AllocationFactors& f, const VirtualInputs<T>& u,
                                 double max_omega_sq, AllocationMode mode) {
  if (f.frame == RotorFrame::kPlus) [[likely]]
    return allocate(f, u, max_omega_sq, mode);
  return allocate_any_layout(f, u, max_omega_sq, mode);
}

// The same for the vehicle v's factors.
template <typename T>
AllocationResult<T> allocate(const VehicleParams& v, const VirtualInputs<T>& u, double max_omega_sq,
                             AllocationMode mode) {
  return allocate_for(AllocationFactors(v), u, max_omega_sq, mode);
}

}  // namespace quadtune
