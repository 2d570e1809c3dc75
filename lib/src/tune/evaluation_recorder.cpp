#include "evaluation_recorder.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace quadtune {

namespace {
constexpr double kFeasibilityTolerance = 1e-6;
}

EvaluationRecorder::EvaluationRecorder(TuningProblem& p, const OptimizerOptions& o,
                                       const RunControl& c)
    : problem_(p),
      options_(o),
      control_(c),
      start_(std::chrono::steady_clock::now()),
      c_(p.constraints().size()) {}

double EvaluationRecorder::violation(const double* x) {
  if (problem_.constraints().empty()) return 0.0;
  problem_.constraint_values(x, c_.data(), nullptr);
  return violation_of_values();
}

double EvaluationRecorder::violation_of_values() const {
  const auto& specs = problem_.constraints();
  double v = 0.0;
  for (size_t i = 0; i < specs.size(); ++i) v = std::max(v, constraint_violation(specs[i], c_[i]));
  return v;
}

double EvaluationRecorder::cost(const double* x, double* gradient) {
  const double j = problem_.cost(x, gradient);
  record(x, j);
  return j;
}

void EvaluationRecorder::record(const double* x, double j) {
  record_with_violation(x, j, violation(x));
}

void EvaluationRecorder::record_values(const double* x, double j, const double* c) {
  if (c) std::copy(c, c + c_.size(), c_.begin());
  record_with_violation(x, j, c ? violation_of_values() : 0.0);
}

size_t EvaluationRecorder::evaluate_batch(const std::vector<std::vector<double>>& xs,
                                          std::vector<double>* costs,
                                          std::vector<double>* constraints) {
  if (should_stop()) return 0;
  const size_t take =
      std::min(xs.size(), static_cast<size_t>(std::max(0, remaining_evaluations())));
  const std::vector<std::vector<double>> now(xs.begin(), xs.begin() + static_cast<long>(take));
  const size_t m = c_.size();
  problem_.evaluate_batch(now, costs, m > 0 ? constraints : nullptr);
  for (size_t i = 0; i < take; ++i)
    record_values(now[i].data(), (*costs)[i], m > 0 ? constraints->data() + i * m : nullptr);
  return take;
}

void EvaluationRecorder::record_with_violation(const double* x, double j, double v) {
  const bool feasible = v <= kFeasibilityTolerance;
  const bool best_feasible = best_violation_ <= kFeasibilityTolerance;
  bool better = evaluations_ == 0;
  if (!better)
    better =
        feasible ? (!best_feasible || j < best_cost_) : (!best_feasible && v < best_violation_);
  ++evaluations_;
  if (evaluations_ == 1) start_cost_ = j;
  if (better) {
    best_x_.assign(x, x + problem_.dimension());
    best_cost_ = j;
    best_violation_ = v;
    best_c_ = c_;
  }
  history_.push_back({evaluations_, j, best_cost_, elapsed_s()});
  if (control_.on_progress)
    control_.on_progress({evaluations_, options_.max_evaluations, best_cost_, elapsed_s()});
}

double EvaluationRecorder::elapsed_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

Termination EvaluationRecorder::stop_reason() const {
  if (control_.interrupt && control_.interrupt->load()) return Termination::kInterrupted;
  if (evaluations_ >= options_.max_evaluations) return Termination::kMaxEvaluations;
  if (options_.max_time_s > 0.0 && elapsed_s() >= options_.max_time_s) return Termination::kMaxTime;
  return Termination::kConverged;
}

bool EvaluationRecorder::should_stop() const {
  return stop_reason() != Termination::kConverged;
}

OptimizerResult EvaluationRecorder::result(Termination t, std::string message) const {
  OptimizerResult r;
  r.best_x = best_x_;
  r.best_cost = best_cost_;
  r.best_constraints = best_c_;
  r.feasible = best_violation_ <= kFeasibilityTolerance;
  r.start_cost = start_cost_;
  r.evaluations = evaluations_;
  r.elapsed_s = elapsed_s();
  r.termination = t;
  r.message = std::move(message);
  r.history = history_;
  return r;
}

}  // namespace quadtune
