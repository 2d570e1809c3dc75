#include "handwritten_baseline.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace quadtune::bench {
namespace {

constexpr double m = 0.486, d = 0.25, Ix = 3.8278e-3, Iy = 3.8278e-3, Iz = 7.6566e-3;
constexpr double Kfa[3] = {5.5670e-4, 5.5670e-4, 6.3540e-4},
                 Kfd[3] = {5.5670e-4, 5.5670e-4, 6.3540e-4};
constexpr double Kp = 2.9842e-5, Cd = 3.2320e-7, Jr = 2.8385e-5, g = 9.81;
constexpr double b = 280.19, b0 = 189.63, b1 = 6.0612, b2 = 0.0122, Vmax = 12.0;

void f(const double* s, const double* V, double* ds) {
  const double sp = std::sin(s[6]), cp = std::cos(s[6]), st = std::sin(s[7]), ct = std::cos(s[7]);
  const double ss = std::sin(s[8]), cs = std::cos(s[8]);
  double w[4], w2[4];
  for (int i = 0; i < 4; ++i) {
    w[i] = std::max(s[12 + i], 0.0);
    w2[i] = w[i] * w[i];
  }
  const double U1 = Kp * (w2[0] + w2[1] + w2[2] + w2[3]), U2 = Kp * (w2[2] - w2[0]);
  const double U3 = Kp * (w2[3] - w2[1]), U4 = Cd * (w2[0] - w2[1] + w2[2] - w2[3]);
  const double Ob = w[0] - w[1] + w[2] - w[3];
  const double p = s[9], q = s[10], r = s[11];
  for (int i = 0; i < 3; ++i) ds[i] = s[3 + i];
  ds[3] = (-Kfd[0] * s[3] + (cp * st * cs + sp * ss) * U1) / m;
  ds[4] = (-Kfd[1] * s[4] + (cp * st * ss - sp * cs) * U1) / m;
  ds[5] = (-Kfd[2] * s[5] + cp * ct * U1) / m - g;
  ds[6] = p + sp * st / ct * q + cp * st / ct * r;
  ds[7] = cp * q - sp * r;
  ds[8] = (sp * q + cp * r) / ct;
  ds[9] = ((Iy - Iz) * q * r - Kfa[0] * p * std::abs(p) - Jr * Ob * q + d * U2) / Ix;
  ds[10] = ((Iz - Ix) * p * r - Kfa[1] * q * std::abs(q) + Jr * Ob * p + d * U3) / Iy;
  ds[11] = ((Ix - Iy) * p * q - Kfa[2] * r * std::abs(r) + U4) / Iz;
  for (int i = 0; i < 4; ++i) {
    const double a = b * V[i] - b0 - b1 * w[i] - b2 * w2[i];
    ds[12 + i] = (w[i] <= 0.0 && a < 0.0) ? 0.0 : a;
  }
}

double step_ref(double t, double t1, double t2, double v0, double v1, double v2) {
  return t < t1 ? v0 : (t < t2 ? v1 : v2);
}

}  // namespace

double handwritten_aerodrome() {
  const double dt = 1e-3, pi = std::numbers::pi;
  const double wmax = 318.8, smax = wmax * wmax;
  double s[16] = {0};
  for (int i = 0; i < 4; ++i) s[12 + i] = std::sqrt(m * g / (4 * Kp));
  double iz = 0.0, ise = 0.0;
  for (int k = 0; k < 50000; ++k) {
    const double t = k * dt;
    const double xd = step_ref(t, 5, 20, 0, 5, -7), yd = step_ref(t, 15, 35, 0, 5, -7);
    const double zd = t < 40 ? 5.0 : 0.0, psid = std::fmod(t, 25.0) < 12.5 ? pi / 8 : 0.0;
    double ux = 0.07 * (xd - s[0]) - 0.5 * s[3], uy = 0.1 * (yd - s[1]) - 0.7 * s[4];
    const double n = std::hypot(ux, uy), nmax = std::sin(35.0 * pi / 180);
    if (n > nmax) {
      ux *= nmax / n;
      uy *= nmax / n;
    }
    const double phid = std::asin(ux * std::sin(psid) - uy * std::cos(psid));
    const double thd = std::asin((ux * std::cos(psid) + uy * std::sin(psid)) / std::cos(phid));
    iz += (zd - s[2]) * dt;
    const double sp = std::sin(s[6]), cp = std::cos(s[6]), st = std::sin(s[7]), ct = std::cos(s[7]);
    const double U1 = (m * g + 18 * (zd - s[2]) + 8 * iz - 12 * s[5]) / std::max(cp * ct, 0.1);
    const double phidot = s[9] + sp * st / ct * s[10] + cp * st / ct * s[11];
    const double thdot = cp * s[10] - sp * s[11], psidot = (sp * s[10] + cp * s[11]) / ct;
    const double U2 = 1.0 * (phid - s[6]) - 0.8 * phidot, U3 = 0.5 * (thd - s[7]) - 4.0 * thdot;
    const double U4 = 1.2 * (psid - s[8]) - 1.2 * psidot;
    const double c = U1 / (4 * Kp), r = U2 / (2 * Kp), p = U3 / (2 * Kp), y = U4 / (4 * Cd);
    const double sq[4] = {c - r + y, c - p - y, c + r + y, c + p - y};
    double V[4];
    for (int i = 0; i < 4; ++i) {
      const double wd = std::sqrt(std::clamp(sq[i], 0.0, smax)), w = std::max(s[12 + i], 0.0);
      V[i] = std::clamp((50 * (wd - w) + b0 + b1 * w + b2 * w * w) / b, 0.0, Vmax);
    }
    double k1[16], k2[16], k3[16], k4[16], tmp[16];
    f(s, V, k1);
    for (int i = 0; i < 16; ++i) tmp[i] = s[i] + 0.5 * dt * k1[i];
    f(tmp, V, k2);
    for (int i = 0; i < 16; ++i) tmp[i] = s[i] + 0.5 * dt * k2[i];
    f(tmp, V, k3);
    for (int i = 0; i < 16; ++i) tmp[i] = s[i] + dt * k3[i];
    f(tmp, V, k4);
    for (int i = 0; i < 16; ++i) s[i] += dt / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    ise += ((xd - s[0]) * (xd - s[0]) + (yd - s[1]) * (yd - s[1]) + (zd - s[2]) * (zd - s[2])) * dt;
  }
  return ise;
}

}  // namespace quadtune::bench
