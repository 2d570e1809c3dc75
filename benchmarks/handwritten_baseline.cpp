#include "handwritten_baseline.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace quadtune::bench {
namespace {

constexpr double m = 0.486, d = 0.25, Ix = 3.8278e-3, Iy = 3.8278e-3, Iz = 7.6566e-3;
constexpr double Kfa[3] = {5.5670e-4, 5.5670e-4, 6.3540e-4},
                 Kfd[3] = {5.5670e-4, 5.5670e-4, 6.3540e-4};
constexpr double Kp = 2.9842e-5, Cd = 3.2320e-7, Jr = 2.8385e-5, g = 9.81;
constexpr double b = 280.19, b0 = 189.63, b1 = 6.0612, b2 = 0.0122, Vmax = 12.0;

// Reciprocals once: a division costs several multiplications, and without -ffast-math the
// compiler may not turn x / m into x * (1 / m) itself (the rounding differs).
constexpr double inv_m = 1.0 / m, inv_Ix = 1.0 / Ix, inv_Iy = 1.0 / Iy, inv_Iz = 1.0 / Iz;

// sin(a + d), cos(a + d) from s = sin a, c = cos a: for a small step (|d| <= 1/16) the
// angle-addition formulas with the Taylor series of sin d and cos d − 1 to d⁹ and d¹⁰, as the
// library steps an RK4 stage's attitude from its step's (scalar.hpp sin_cos_after_step), else
// libm. Inlined: a call for each of the 9 a step cost 0.3 ms of the 9 (one guard a stage instead
// of one an angle, 1 ms).
[[gnu::always_inline]] inline void sin_cos_after_step(double a, double s, double c, double d,
                                                      double& so, double& co) {
  if (!(std::abs(d) <= 1.0 / 16.0)) {
    so = std::sin(a);
    co = std::cos(a);
    return;
  }
  const double d2 = d * d;
  const double sd =
      d * (1 + d2 * (-1 / 6.0 + d2 * (1 / 120.0 + d2 * (-1 / 5040.0 + d2 * (1 / 362880.0)))));
  const double cm1 =
      d2 * (-0.5 + d2 * (1 / 24.0 + d2 * (-1 / 720.0 + d2 * (1 / 40320.0 - d2 * (1 / 3628800.0)))));
  so = s + (s * cm1 + c * sd);
  co = c + (c * cm1 - s * sd);
}

// The sines and cosines of roll, pitch and yaw: the controller and the first RK4 stage take
// those of the step's own state (computed once for both), the other stages step them by the
// stage's h·η̇ (sin_cos_after_step).
struct Trig {
  double sp, cp, st, ct, ss, cs;
  Trig(const Trig& at, const double* stage, const double* k, double h) {
    sin_cos_after_step(stage[6], at.sp, at.cp, h * k[6], sp, cp);
    sin_cos_after_step(stage[7], at.st, at.ct, h * k[7], st, ct);
    sin_cos_after_step(stage[8], at.ss, at.cs, h * k[8], ss, cs);
  }
  explicit Trig(const double* s)
      : sp(std::sin(s[6])),
        cp(std::cos(s[6])),
        st(std::sin(s[7])),
        ct(std::cos(s[7])),
        ss(std::sin(s[8])),
        cs(std::cos(s[8])) {}
};

void f(const double* s, const double* V, const Trig& tr, double* ds) {
  const double sp = tr.sp, cp = tr.cp, st = tr.st, ct = tr.ct, ss = tr.ss, cs = tr.cs;
  const double sec = 1.0 / ct, tt = st * sec;
  double w[4], w2[4];
  // Both rotor loops unrolled (the pragmas) rather than left to GCC's loop vectorizer: the
  // native build read a stage's four rotor rows, stored one by one, as one 256-bit load (a
  // failed store-to-load forward), and the second loop ran behind a run-time alias check. The
  // whole loop took 11.7 ms native and 10.7 portable that way, 10.0 and 10.4 unrolled.
#pragma GCC unroll 4
  for (int i = 0; i < 4; ++i) {
    w[i] = std::max(s[12 + i], 0.0);
    w2[i] = w[i] * w[i];
  }
  const double U1 = Kp * (w2[0] + w2[1] + w2[2] + w2[3]), U2 = Kp * (w2[2] - w2[0]);
  const double U3 = Kp * (w2[3] - w2[1]), U4 = Cd * (w2[0] - w2[1] + w2[2] - w2[3]);
  const double Ob = w[0] - w[1] + w[2] - w[3];
  const double p = s[9], q = s[10], r = s[11];
  for (int i = 0; i < 3; ++i) ds[i] = s[3 + i];
  ds[3] = (-Kfd[0] * s[3] + (cp * st * cs + sp * ss) * U1) * inv_m;
  ds[4] = (-Kfd[1] * s[4] + (cp * st * ss - sp * cs) * U1) * inv_m;
  ds[5] = (-Kfd[2] * s[5] + cp * ct * U1) * inv_m - g;
  ds[6] = p + (sp * q + cp * r) * tt;
  ds[7] = cp * q - sp * r;
  ds[8] = (sp * q + cp * r) * sec;
  ds[9] = ((Iy - Iz) * q * r - Kfa[0] * p * std::abs(p) - Jr * Ob * q + d * U2) * inv_Ix;
  ds[10] = ((Iz - Ix) * p * r - Kfa[1] * q * std::abs(q) + Jr * Ob * p + d * U3) * inv_Iy;
  ds[11] = ((Ix - Iy) * p * q - Kfa[2] * r * std::abs(r) + U4) * inv_Iz;
#pragma GCC unroll 4
  for (int i = 0; i < 4; ++i) {
    const double a = b * V[i] - b0 - b1 * w[i] - b2 * w2[i];
    ds[12 + i] = (w[i] <= 0.0 && a < 0.0) ? 0.0 : a;
  }
}

double step_ref(double t, double t1, double t2, double v0, double v1, double v2) {
  return t < t1 ? v0 : (t < t2 ? v1 : v2);
}

// The prioritized inverse of the allocation (SPEC §4, the library's default): roll and pitch
// first (at most half the rotor range each way), then the collective within what they leave,
// yaw last with the headroom left. Returns the four squared rotor speeds in [0, smax].
// Inlined: with two loops calling it GCC kept one out-of-line copy, and the yardstick's loop took
// 0.8 M instructions more than when it was the only caller.
[[gnu::always_inline]] inline void prioritized_mix(double U1, double U2, double U3, double U4,
                                                   double smax, double* sq) {
  double c = U1 * (1 / (4 * Kp)), r = U2 * (1 / (2 * Kp)), p = U3 * (1 / (2 * Kp)),
         y = U4 * (1 / (4 * Cd));
  r = std::clamp(r, -smax / 2, smax / 2);
  p = std::clamp(p, -smax / 2, smax / 2);
  const double rp = std::max(std::abs(r), std::abs(p));
  c = std::min(std::max(c, rp), smax - rp);
  const double s1 = c - r, s3 = c + r, s2 = c - p, s4 = c + p;
  const double up = std::min(smax - std::max(s1, s3), std::min(s2, s4));
  const double down = std::min(std::min(s1, s3), smax - std::max(s2, s4));
  y = std::max(std::min(y, up), -down);
  sq[0] = s1 + y, sq[1] = s2 - y, sq[2] = s3 + y, sq[3] = s4 - y;
}

// One axis of the gains-as-data loop: PID with conditional integration, as SPEC §4 gives every
// integrator (the integral holds while the output is past a limit and the error pushes it further
// out), the output clamped to [lo, hi].
[[gnu::always_inline]] inline double pid_axis(const HandwrittenPid& g, double& integral, double e,
                                              double e_rate, double dt, double lo, double hi) {
  const double unsat = g.kp * e + g.kd * e_rate, trial = integral + e * dt;
  const double out = unsat + g.ki * trial, push = e * g.ki;
  if (!((out > hi && push > 0) || (out < lo && push < 0))) integral = trial;
  return std::clamp(unsat + g.ki * integral, lo, hi);
}

// kGainsAsData = false: Table 3.3's gains written into the code (the yardstick), so the compiler
// folds them and the five loops without an integral have none. true: the 18 gains read from
// `gains` and all six loops with their integral, as a loop that a tuner flies with new gains
// must be.
template <bool kGainsAsData>
HandwrittenFigures fly_aerodrome(const HandwrittenGains& gains) {
  const double dt = 1e-3, pi = std::numbers::pi;
  // The rotors' top speed, where b Vmax − β0 − β1 ω − β2 ω² = 0 (2.37), and the limits the
  // PID's outputs are clamped to (SPEC §4): thrust, roll/pitch force and yaw torque at it.
  const double wmax = (-b1 + std::sqrt(b1 * b1 + 4 * b2 * (b * Vmax - b0))) / (2 * b2);
  const double smax = wmax * wmax, weight = m * g;
  const double thrust_max = 4 * Kp * smax, force_max = Kp * smax, yaw_max = 2 * Cd * smax;
  const double nmax = std::sin(35.0 * pi / 180);
  double s[16] = {0};
  for (int i = 0; i < 4; ++i) s[12 + i] = std::sqrt(m * g / (4 * Kp));
  double iz = 0.0, ise = 0.0, itae = 0.0, min_cos_tilt = 1.0;
  double ix = 0.0, iy = 0.0, iroll = 0.0, ipitch = 0.0, iyaw = 0.0;  // kGainsAsData only
  // ψd is piecewise constant: its sine and cosine are taken when it changes.
  double psid_prev = std::numeric_limits<double>::quiet_NaN(), spd = 0.0, cpd = 1.0;
  for (int k = 0; k < 50000; ++k) {
    const double t = k * dt;
    const double xd = step_ref(t, 5, 20, 0, 5, -7), yd = step_ref(t, 15, 35, 0, 5, -7);
    const double zd = t < 40 ? 5.0 : 0.0, psid = std::fmod(t, 25.0) < 12.5 ? pi / 8 : 0.0;
    if (psid != psid_prev) {
      spd = std::sin(psid);
      cpd = std::cos(psid);
      psid_prev = psid;
    }
    // Outer loop: PD on x and y (Table 3.3 has no integral there), each output clamped to the
    // tilt limit, then the limit on the thrust vector's tilt.
    double ux, uy;
    if constexpr (kGainsAsData) {
      ux = pid_axis(gains.x, ix, xd - s[0], -s[3], dt, -nmax, nmax);
      uy = pid_axis(gains.y, iy, yd - s[1], -s[4], dt, -nmax, nmax);
    } else {
      ux = std::clamp(0.07 * (xd - s[0]) - 0.5 * s[3], -nmax, nmax);
      uy = std::clamp(0.1 * (yd - s[1]) - 0.7 * s[4], -nmax, nmax);
    }
    const double n2 = ux * ux + uy * uy;
    if (n2 > nmax * nmax) {  // scale the horizontal command back along its direction
      const double k_n = nmax / std::sqrt(n2);
      ux *= k_n;
      uy *= k_n;
    }
    const double sin_phid = ux * spd - uy * cpd;  // |.| <= sin 35° after the tilt limit
    const double phid = std::asin(sin_phid);
    const double thd = std::asin((ux * cpd + uy * spd) / std::sqrt(1.0 - sin_phid * sin_phid));
    // Altitude PID with conditional integration: the integral holds while the output is past
    // its limit and the error pushes it further out (SPEC §4, every integrator has anti-windup).
    double u1_pid;
    if constexpr (kGainsAsData) {
      u1_pid = pid_axis(gains.z, iz, zd - s[2], -s[5], dt, -weight, thrust_max - weight);
    } else {
      const double ez_now = zd - s[2], uz = 18 * ez_now - 12 * s[5];
      const double iz_trial = iz + ez_now * dt, uz_trial = uz + 8 * iz_trial;
      if (!((uz_trial > thrust_max - weight && ez_now > 0) || (uz_trial < -weight && ez_now < 0)))
        iz = iz_trial;
      u1_pid = std::clamp(uz + 8 * iz, -weight, thrust_max - weight);
    }
    const Trig tr(s);
    const double sp = tr.sp, cp = tr.cp, st = tr.st, ct = tr.ct;
    {
      // The metrics the missions keep too, of the step's state against its reference, by the
      // left rectangle rule (metrics/error_integrals.hpp): ISE and ITAE of the position error,
      // the peak tilt as the smallest cos φ cos θ (its acos once at the end), from the attitude
      // trigonometry the controller needs anyway.
      const double ex = xd - s[0], ey = yd - s[1], ez = zd - s[2];
      const double e2 = ex * ex + ey * ey + ez * ez;
      ise += e2 * dt;
      itae += t * std::sqrt(e2) * dt;
      min_cos_tilt = std::min(min_cos_tilt, cp * ct);
    }
    const double sec = 1.0 / ct;
    const double U1 = (weight + u1_pid) / std::max(cp * ct, 0.1);
    const double phidot = s[9] + (sp * s[10] + cp * s[11]) * st * sec;
    const double thdot = cp * s[10] - sp * s[11], psidot = (sp * s[10] + cp * s[11]) * sec;
    // Inner loop: PD on roll, pitch and yaw (the heading error wrapped), clamped to what the
    // rotors can give at full speed.
    double epsi = psid - s[8];
    if (!(epsi > -pi && epsi <= pi)) epsi = std::remainder(epsi, 2 * pi);
    double U2, U3, U4;
    if constexpr (kGainsAsData) {
      U2 = pid_axis(gains.roll, iroll, phid - s[6], -phidot, dt, -force_max, force_max);
      U3 = pid_axis(gains.pitch, ipitch, thd - s[7], -thdot, dt, -force_max, force_max);
      U4 = pid_axis(gains.yaw, iyaw, epsi, -psidot, dt, -yaw_max, yaw_max);
    } else {
      U2 = std::clamp(1.0 * (phid - s[6]) - 0.8 * phidot, -force_max, force_max);
      U3 = std::clamp(0.5 * (thd - s[7]) - 4.0 * thdot, -force_max, force_max);
      U4 = std::clamp(1.2 * epsi - 1.2 * psidot, -yaw_max, yaw_max);
    }
    double sq[4], V[4];
    prioritized_mix(U1, U2, U3, U4, smax, sq);
    for (int i = 0; i < 4; ++i) {
      const double wd = std::sqrt(std::max(sq[i], 0.0)), w = std::max(s[12 + i], 0.0);
      V[i] = std::clamp((50 * (wd - w) + b0 + b1 * w + b2 * w * w) * (1 / b), 0.0, Vmax);
    }
    double k1[16], k2[16], k3[16], k4[16], tmp[16];
    f(s, V, tr, k1);
    for (int i = 0; i < 16; ++i) tmp[i] = s[i] + 0.5 * dt * k1[i];
    f(tmp, V, Trig(tr, tmp, k1, 0.5 * dt), k2);
    for (int i = 0; i < 16; ++i) tmp[i] = s[i] + 0.5 * dt * k2[i];
    f(tmp, V, Trig(tr, tmp, k2, 0.5 * dt), k3);
    for (int i = 0; i < 16; ++i) tmp[i] = s[i] + dt * k3[i];
    f(tmp, V, Trig(tr, tmp, k3, dt), k4);
    for (int i = 0; i < 16; ++i) s[i] += dt / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  }
  // The final state: its tilt counts, its error covers no time (the rectangle rule's last
  // sample has width 0).
  min_cos_tilt = std::min(min_cos_tilt, std::cos(s[6]) * std::cos(s[7]));
  return {ise, itae, std::acos(min_cos_tilt)};
}

}  // namespace

HandwrittenFigures handwritten_aerodrome() {
  return fly_aerodrome<false>(HandwrittenGains{});
}

HandwrittenFigures handwritten_aerodrome(const HandwrittenGains& gains) {
  return fly_aerodrome<true>(gains);
}

}  // namespace quadtune::bench
