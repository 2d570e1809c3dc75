#include "quadtune/linear/margins.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>

namespace quadtune {
namespace {

constexpr double kPi = std::numbers::pi;

// A discrete-time loop is looked at up to just below its Nyquist frequency π/T, over at least
// four decades: a sample time so long that π/T falls near or below the grid's lowest frequency
// moves the grid down with it (else the grid ran backwards and the margins were nonsense).
MarginOptions for_system(MarginOptions o, const StateSpace& L) {
  if (L.sample_time_s > 0.0) {
    o.max_frequency_rad_s = std::min(o.max_frequency_rad_s, 0.999 * kPi / L.sample_time_s);
    if (o.min_frequency_rad_s > 1e-4 * o.max_frequency_rad_s)
      o.min_frequency_rad_s = 1e-8 * o.max_frequency_rad_s;
  }
  return o;
}

std::vector<double> log_grid(const MarginOptions& o) {
  const double decades = std::log10(o.max_frequency_rad_s / o.min_frequency_rad_s);
  const int n = std::max(2, static_cast<int>(std::ceil(decades * o.points_per_decade)) + 1);
  std::vector<double> w(n);
  for (int i = 0; i < n; ++i) w[i] = o.min_frequency_rad_s * std::pow(10.0, decades * i / (n - 1));
  return w;
}

// Root of f between a and b (f(a), f(b) of opposite signs): the Illinois variant of regula
// falsi in log ω, to 1e-12 relative (superlinear: about ten evaluations).
double bisect(const std::function<double(double)>& f, double a, double b) {
  double la = std::log(a), lb = std::log(b), fa = f(a), fb = f(b);
  int side = 0;
  for (int k = 0; k < 100 && lb - la > 1e-12; ++k) {
    const double lc = (la * fb - lb * fa) / (fb - fa);
    const double fc = f(std::exp(lc));
    if (fc == 0.0) return std::exp(lc);
    if ((fc < 0.0) == (fb < 0.0)) {
      lb = lc;
      fb = fc;
      if (side == -1) fa *= 0.5;
      side = -1;
    } else {
      la = lc;
      fa = fc;
      if (side == 1) fb *= 0.5;
      side = 1;
    }
  }
  return std::exp(0.5 * (la + lb));
}

// Maximum of f on [a, c] around b (golden section in log ω).
double golden_max(const std::function<double(double)>& f, double a, double c, double* where) {
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double la = std::log(a), lc = std::log(c);
  double l1 = lc - g * (lc - la), l2 = la + g * (lc - la);
  double f1 = f(std::exp(l1)), f2 = f(std::exp(l2));
  for (int k = 0; k < 60 && lc - la > 1e-7; ++k) {
    if (f1 > f2) {
      lc = l2;
      l2 = l1;
      f2 = f1;
      l1 = lc - g * (lc - la);
      f1 = f(std::exp(l1));
    } else {
      la = l1;
      l1 = l2;
      f1 = f2;
      l2 = la + g * (lc - la);
      f2 = f(std::exp(l2));
    }
  }
  *where = std::exp(0.5 * (la + lc));
  return std::max(f1, f2);
}

double wrap_deg(double a) {  // to (−180, 180]
  a = std::fmod(a + 180.0, 360.0);
  if (a <= 0.0) a += 360.0;
  return a - 180.0;
}

// Largest of f over the grid w, where it takes the values v, refined around the best grid point.
double peak(const std::function<double(double)>& f, const std::vector<double>& w,
            const std::vector<double>& v, double* where) {
  size_t best = 0;
  for (size_t i = 0; i < w.size(); ++i)
    if (v[i] > v[best]) best = i;
  const double a = w[best == 0 ? 0 : best - 1], c = w[std::min(best + 1, w.size() - 1)];
  double at = w[best];
  const double refined = a < c ? golden_max(f, a, c, &at) : v[best];
  if (refined >= v[best]) {
    *where = at;
    return refined;
  }
  *where = w[best];
  return v[best];
}

double peak(const std::function<double(double)>& f, const std::vector<double>& w, double* where) {
  std::vector<double> v(w.size());
  for (size_t i = 0; i < w.size(); ++i) v[i] = f(w[i]);
  return peak(f, w, v, where);
}

// Osborne balancing: diagonal d minimising (approximately) σ̄(diag(d) M diag(d)⁻¹).
Eigen::MatrixXcd balanced(const Eigen::MatrixXcd& M) {
  const int m = static_cast<int>(M.rows());
  Eigen::VectorXd d = Eigen::VectorXd::Ones(m);
  Eigen::MatrixXcd B = M;
  for (int sweep = 0; sweep < 20; ++sweep) {
    for (int i = 0; i < m; ++i) {
      double row = 0.0, col = 0.0;
      for (int j = 0; j < m; ++j)
        if (j != i) row += std::norm(B(i, j)), col += std::norm(B(j, i));
      if (row <= 0.0 || col <= 0.0) continue;
      const double f = std::pow(col / row, 0.25);  // balances the off-diagonal 2-norms
      B.row(i) *= f;
      B.col(i) /= f;
    }
  }
  return B;
}

}  // namespace

DiskMargin disk_margin_from_alpha(double alpha, double frequency) {
  DiskMargin d;
  d.alpha = alpha;
  d.frequency_rad_s = frequency;
  if (alpha >= 2.0) {
    d.gain_lower = 0.0;
    d.gain_upper = LoopMargins::kInf;
  } else {
    d.gain_lower = (2.0 - alpha) / (2.0 + alpha);
    d.gain_upper = (2.0 + alpha) / (2.0 - alpha);
  }
  d.phase_deg = 2.0 * std::atan(alpha / 2.0) * 180.0 / kPi;
  return d;
}

bool feedback_is_stable(const StateSpace& L) {
  if (L.states() == 0) return true;
  const int m = L.inputs();
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(m, m);
  // u = −y:  u = −(I + D)⁻¹ C x,  ẋ = (A − B (I + D)⁻¹ C) x.
  const Eigen::MatrixXd Acl = L.A - L.B * (I + L.D).inverse() * L.C;
  const Eigen::VectorXcd ev = Eigen::EigenSolver<Eigen::MatrixXd>(Acl, false).eigenvalues();
  const bool discrete = L.sample_time_s > 0.0;
  for (int i = 0; i < ev.size(); ++i)
    if (discrete ? std::abs(ev[i]) >= 1.0 : ev[i].real() >= 0.0) return false;
  return true;
}

LoopMargins loop_margins(const StateSpace& L, const MarginOptions& options) {
  const MarginOptions o = for_system(options, L);
  LoopMargins r;
  const FrequencyResponse f(L);
  const std::vector<double> w = log_grid(o);
  std::vector<std::complex<double>> g(w.size());
  for (size_t i = 0; i < w.size(); ++i) g[i] = f.siso(w[i]);
  auto log_gain = [&](double x) { return std::log(std::abs(f.siso(x))); };
  auto imag = [&](double x) { return f.siso(x).imag(); };
  for (size_t i = 0; i + 1 < w.size(); ++i) {
    const double la = std::log(std::abs(g[i])), lb = std::log(std::abs(g[i + 1]));
    if ((la < 0.0) != (lb < 0.0)) {  // gain crossover
      const double wc = bisect(log_gain, w[i], w[i + 1]);
      const double pm = wrap_deg(180.0 + std::arg(f.siso(wc)) * 180.0 / kPi);
      r.phase_margins.push_back({wc, pm});
      double pm_pos = std::fmod(pm, 360.0);
      if (pm_pos < 0.0) pm_pos += 360.0;
      r.delay_margins.push_back({wc, pm_pos * kPi / 180.0 / wc});
    }
    const double ia = g[i].imag(), ib = g[i + 1].imag();
    if ((ia < 0.0) != (ib < 0.0)) {  // L crosses the real axis: a phase crossover if negative
      const double wp = bisect(imag, w[i], w[i + 1]);
      const std::complex<double> lp = f.siso(wp);
      if (lp.real() < 0.0) r.gain_margins.push_back({wp, -20.0 * std::log10(std::abs(lp))});
    }
  }
  for (const Crossing& c : r.gain_margins)
    if (std::abs(c.value) < std::abs(r.gain_margin_db))
      r.gain_margin_db = c.value, r.phase_crossover_rad_s = c.frequency_rad_s;
  for (const Crossing& c : r.phase_margins)
    if (c.value < r.phase_margin_deg)
      r.phase_margin_deg = c.value, r.gain_crossover_rad_s = c.frequency_rad_s;
  for (const Crossing& c : r.delay_margins) r.delay_margin_s = std::min(r.delay_margin_s, c.value);
  if (!o.disk_margin) return r;
  r.closed_loop_stable = feedback_is_stable(L);
  if (r.closed_loop_stable) {
    auto s_minus_half_of = [](std::complex<double> l) { return std::abs(1.0 / (1.0 + l) - 0.5); };
    auto s_minus_half = [&](double x) { return s_minus_half_of(f.siso(x)); };
    std::vector<double> v(w.size());  // on the grid, from the response already computed
    for (size_t i = 0; i < w.size(); ++i) v[i] = s_minus_half_of(g[i]);
    double at = 0.0;
    const double p = peak(s_minus_half, w, v, &at);
    r.disk = disk_margin_from_alpha(1.0 / p, at);
  } else {
    r.disk = disk_margin_from_alpha(0.0, std::numeric_limits<double>::quiet_NaN());
  }
  return r;
}

DiskMargin multiloop_disk_margin(const StateSpace& L, const MarginOptions& options) {
  const MarginOptions o = for_system(options, L);
  if (!feedback_is_stable(L))
    return disk_margin_from_alpha(0.0, std::numeric_limits<double>::quiet_NaN());
  const FrequencyResponse f(L);
  const int m = L.inputs();
  const Eigen::MatrixXcd I = Eigen::MatrixXcd::Identity(m, m);
  auto bound = [&](double x) {
    const Eigen::MatrixXcd S = (I + f.at(x)).inverse();
    const Eigen::MatrixXcd M = balanced(S - 0.5 * I);
    return Eigen::JacobiSVD<Eigen::MatrixXcd>(M).singularValues()(0);
  };
  double at = 0.0;
  const double p = peak(bound, log_grid(o), &at);
  return disk_margin_from_alpha(1.0 / p, at);
}

}  // namespace quadtune
