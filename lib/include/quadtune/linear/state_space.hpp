// A continuous-time linear model  ẋ = A x + B u,  y = C x + D u,  and its frequency response
// G(jω) = C (jω I − A)⁻¹ B + D.
//
// The response is evaluated on the Hessenberg form of A (computed once), so each frequency costs
// one O(n²) solve instead of an O(n³) factorisation.
//
//   StateSpace L = ...;                          // SISO: B is n x 1, C is 1 x n
//   FrequencyResponse f(L);
//   std::complex<double> g = f.siso(2.0);        // L(2j)
#pragma once

#include <Eigen/Dense>
#include <complex>
#include <string>
#include <vector>

namespace quadtune {

// The most states a loop transfer given from outside may have (a report read back, Python's
// margins()): its analysis is O(n^3); quadtune's own loops have at most about 40.
inline constexpr long kMaxLoopStates = 500;

struct StateSpace {
  Eigen::MatrixXd A, B, C, D;
  std::vector<std::string> state_names, input_names, output_names;  // optional
  // 0: continuous time. > 0: discrete time x[k+1] = A x[k] + B u[k] with this sample time [s];
  // the frequency response is then G(e^{jωT}).
  double sample_time_s = 0.0;

  int states() const { return static_cast<int>(A.rows()); }
  int inputs() const { return static_cast<int>(B.cols()); }
  int outputs() const { return static_cast<int>(C.rows()); }
};

// N(s)/D(s) (coefficients from the highest power; proper: deg N <= deg D) in controllable
// canonical form.
StateSpace from_transfer_function(const std::vector<double>& numerator,
                                  const std::vector<double>& denominator);

class FrequencyResponse {
 public:
  explicit FrequencyResponse(const StateSpace& sys);

  // G(jω), outputs x inputs.
  Eigen::MatrixXcd at(double w_rad_s) const;
  // G(jω) of a single-input single-output model.
  std::complex<double> siso(double w_rad_s) const;

 private:
  // Solves (s I − H) X = rhs for upper Hessenberg H, s = jω or e^{jωT}; X overwrites rhs.
  void solve(double w, Eigen::MatrixXcd& rhs) const;
  std::complex<double> shift(double w) const {
    return T_ > 0.0 ? std::polar(1.0, w * T_) : std::complex<double>(0.0, w);
  }

  Eigen::MatrixXd H_;   // Qᵀ A Q, upper Hessenberg
  Eigen::MatrixXd Bq_;  // Qᵀ B
  Eigen::MatrixXd Cq_;  // C Q
  Eigen::MatrixXd D_;
  double T_ = 0.0;
  mutable Eigen::MatrixXcd work_;  // the shifted matrix, reused (not thread-safe)
  mutable Eigen::MatrixXcd rhs_;
};

}  // namespace quadtune
