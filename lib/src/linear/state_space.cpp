#include "quadtune/linear/state_space.hpp"

#include <cassert>
#include <cmath>

namespace quadtune {

StateSpace from_transfer_function(const std::vector<double>& num, const std::vector<double>& den) {
  assert(!den.empty() && den[0] != 0.0 && num.size() <= den.size());
  const int n = static_cast<int>(den.size()) - 1;
  std::vector<double> a(den.size()), b(den.size(), 0.0);  // monic, numerator padded
  for (size_t i = 0; i < den.size(); ++i) a[i] = den[i] / den[0];
  for (size_t i = 0; i < num.size(); ++i) b[den.size() - num.size() + i] = num[i] / den[0];
  StateSpace s;
  s.A = Eigen::MatrixXd::Zero(n, n);
  s.B = Eigen::MatrixXd::Zero(n, 1);
  s.C = Eigen::MatrixXd::Zero(1, n);
  s.D = Eigen::MatrixXd::Constant(1, 1, b[0]);
  for (int i = 0; i + 1 < n; ++i) s.A(i, i + 1) = 1.0;
  for (int j = 0; j < n; ++j) {
    s.A(n - 1, j) = -a[n - j];
    s.C(0, j) = b[n - j] - a[n - j] * b[0];
  }
  if (n > 0) s.B(n - 1, 0) = 1.0;
  return s;
}

FrequencyResponse::FrequencyResponse(const StateSpace& sys) : D_(sys.D), T_(sys.sample_time_s) {
  const int n = sys.states();
  if (n == 0) {
    Bq_ = sys.B;
    Cq_ = sys.C;
    return;
  }
  Eigen::HessenbergDecomposition<Eigen::MatrixXd> hess(sys.A);
  const Eigen::MatrixXd Q = hess.matrixQ();
  H_ = hess.matrixH();
  Bq_ = Q.transpose() * sys.B;
  Cq_ = sys.C * Q;
  work_.resize(n, n);
  rhs_.resize(n, sys.B.cols());
}

void FrequencyResponse::solve(double w, Eigen::MatrixXcd& rhs) const {
  const int n = static_cast<int>(H_.rows());
  Eigen::MatrixXcd& M = work_;
  M = -H_.cast<std::complex<double>>();
  for (int i = 0; i < n; ++i) M(i, i) += shift(w);
  // Gaussian elimination with partial pivoting: only M(k+1, k) lies below the diagonal.
  for (int k = 0; k + 1 < n; ++k) {
    if (std::abs(M(k + 1, k)) > std::abs(M(k, k))) {
      M.row(k).tail(n - k).swap(M.row(k + 1).tail(n - k));
      rhs.row(k).swap(rhs.row(k + 1));
    }
    if (M(k, k) == 0.0) continue;  // singular: jω is an eigenvalue of A
    const std::complex<double> l = M(k + 1, k) / M(k, k);
    M.row(k + 1).tail(n - k - 1) -= l * M.row(k).tail(n - k - 1);
    rhs.row(k + 1) -= l * rhs.row(k);
  }
  for (int k = n - 1; k >= 0; --k) {
    for (int j = k + 1; j < n; ++j) rhs.row(k) -= M(k, j) * rhs.row(j);
    rhs.row(k) /= M(k, k);
  }
}

Eigen::MatrixXcd FrequencyResponse::at(double w) const {
  Eigen::MatrixXcd g = D_.cast<std::complex<double>>();
  if (H_.rows() == 0) return g;
  rhs_ = Bq_.cast<std::complex<double>>();
  solve(w, rhs_);
  g += Cq_.cast<std::complex<double>>() * rhs_;
  return g;
}

std::complex<double> FrequencyResponse::siso(double w) const {
  assert(Bq_.cols() == 1 && Cq_.rows() == 1);
  using C = std::complex<double>;
  const int n = static_cast<int>(H_.rows());
  if (n == 0) return D_(0, 0);
  // The same elimination as solve(), on raw column-major storage: no temporaries.
  C* M = work_.data();
  C* x = rhs_.data();
  const double* h = H_.data();
  for (int k = 0; k < n * n; ++k) M[k] = -h[k];
  const C sh = shift(w);
  for (int i = 0; i < n; ++i) M[i + i * n] += sh, x[i] = Bq_(i, 0);
  for (int k = 0; k + 1 < n; ++k) {
    if (std::norm(M[k + 1 + k * n]) > std::norm(M[k + k * n])) {
      for (int j = k; j < n; ++j) std::swap(M[k + j * n], M[k + 1 + j * n]);
      std::swap(x[k], x[k + 1]);
    }
    if (M[k + k * n] == 0.0) continue;
    const C l = M[k + 1 + k * n] / M[k + k * n];
    for (int j = k + 1; j < n; ++j) M[k + 1 + j * n] -= l * M[k + j * n];
    x[k + 1] -= l * x[k];
  }
  C g = D_(0, 0);
  for (int k = n - 1; k >= 0; --k) {
    C v = x[k];
    for (int j = k + 1; j < n; ++j) v -= M[k + j * n] * x[j];
    x[k] = v / M[k + k * n];
    g += Cq_(0, k) * x[k];
  }
  return g;
}

}  // namespace quadtune
