// The one interface every optimizer back end works through ("back ends behind one
// interface"). A TuningProblem is a bounded minimisation in n variables,
//
//   minimise J(x)  subject to  lower <= x <= upper,  c_i(x) <= b_i  (i = 1..m),
//
// with an optional least-squares form J(x) ≈ Σ r_k(x)² for Ceres. Gradients and Jacobians are
// exact where the problem can give them (ceres::Jet through the simulation); a problem that
// cannot says so and the back ends that need them fall back to what it offers.
//
//   class Quadratic : public TuningProblem { ... };   // see tests/tune_backend_test.cpp
//   OptimizerResult r = optimize(problem, parse_optimizer("nlopt:LN_BOBYQA"), control);
#pragma once

#include <string>
#include <vector>

namespace quadtune {

// An inequality constraint c(x) <= bound (">=" constraints are stored negated by the caller
// that parses them, and reported in their own sense).
struct ConstraintSpec {
  std::string name;     // e.g. "max_tilt_deg"
  double bound = 0.0;   // the bound in the user's sense
  bool at_most = true;  // true: value <= bound; false: value >= bound
};

class TuningProblem {
 public:
  virtual ~TuningProblem() = default;

  virtual int dimension() const = 0;
  virtual std::vector<double> lower() const = 0;
  virtual std::vector<double> upper() const = 0;
  virtual std::vector<double> start() const = 0;

  // J(x); with gradient != nullptr also dJ/dx (dimension() values). Never NaN or infinite.
  virtual double cost(const double* x, double* gradient) = 0;
  // Many costs at once (no gradients): the problem may evaluate them in parallel. The default
  // calls cost() in order.
  virtual void cost_batch(const std::vector<std::vector<double>>& xs, std::vector<double>* out);
  // Many points' costs and constraint values at once (constraints: xs.size() rows of m, row
  // major; may be null when m = 0), what a population back end asks for. A point's values are
  // the same whatever it is evaluated with. The default calls cost() and constraint_values().
  virtual void evaluate_batch(const std::vector<std::vector<double>>& xs,
                              std::vector<double>* costs, std::vector<double>* constraints);

  // Least-squares form (0 residuals: none). residuals(x, r, J): r has num_residuals() values,
  // J (if not null) is row-major num_residuals() x dimension().
  virtual int num_residuals() const { return 0; }
  virtual void residuals(const double* /*x*/, double* /*r*/, double* /*jacobian*/) {}

  // Constraints c_i(x) in the user's units, each with its spec; jacobian row-major m x n.
  virtual const std::vector<ConstraintSpec>& constraints() const { return no_constraints_; }
  virtual void constraint_values(const double* /*x*/, double* /*c*/, double* /*jacobian*/) {}

  // True when cost(x, gradient) gives an exact gradient (Jet); false: the problem differentiates
  // by central differences (still usable by gradient back ends, at 2n evaluations).
  virtual bool exact_gradient() const { return true; }

 private:
  std::vector<ConstraintSpec> no_constraints_;
};

// Violation of spec by value: > 0 when the constraint is not met (in the constraint's units).
inline double constraint_violation(const ConstraintSpec& spec, double value) {
  return spec.at_most ? value - spec.bound : spec.bound - value;
}

}  // namespace quadtune
