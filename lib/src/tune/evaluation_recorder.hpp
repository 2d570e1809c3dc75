// What the back ends share while they run: the evaluation count, the best point so far (the
// best feasible one when there are constraints, else the least infeasible), the history, and
// the budget (evaluations, time, interrupt). Internal to lib/src/tune.
#pragma once

#include <chrono>
#include <vector>

#include "quadtune/tune/optimizer.hpp"

namespace quadtune {

class EvaluationRecorder {
 public:
  EvaluationRecorder(TuningProblem& p, const OptimizerOptions& o, const RunControl& c);

  // J(x) (and its gradient) through the problem, recorded.
  double cost(const double* x, double* gradient);
  // Records an evaluation the back end made itself (e.g. from residuals): cost J at x.
  void record(const double* x, double cost);
  // Many points through the problem's batch evaluation, cut to the remaining budget and
  // recorded in order: their costs and constraint values (rows of m). Returns how many were
  // evaluated (0 once the budget is spent or an interrupt arrived).
  size_t evaluate_batch(const std::vector<std::vector<double>>& xs, std::vector<double>* costs,
                        std::vector<double>* constraints);

  // True once the budget is spent or an interrupt arrived; reason() says which.
  bool should_stop() const;
  Termination stop_reason() const;
  int evaluations() const { return evaluations_; }
  int remaining_evaluations() const { return options_.max_evaluations - evaluations_; }
  double elapsed_s() const;
  // The best point so far and its J (by the same rule as result(), without copying the history).
  const std::vector<double>& best_x() const { return best_x_; }
  double best_cost() const { return best_cost_; }

  // The result so far, with termination t and message.
  OptimizerResult result(Termination t, std::string message) const;

 private:
  double violation(const double* x);
  // Records J at x with its constraint values c (m of them; null when m = 0).
  void record_values(const double* x, double cost, const double* c);
  void record_with_violation(const double* x, double cost, double violation);
  double violation_of_values() const;  // of c_

  TuningProblem& problem_;
  const OptimizerOptions& options_;
  const RunControl& control_;
  std::chrono::steady_clock::time_point start_;
  int evaluations_ = 0;
  std::vector<double> best_x_, best_c_, c_;
  double best_cost_ = 0.0, best_violation_ = 0.0, start_cost_ = 0.0;
  std::vector<HistoryEntry> history_;
};

}  // namespace quadtune
