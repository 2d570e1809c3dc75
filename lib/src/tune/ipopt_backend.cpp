// Ipopt back end: interior point on J with the problem's constraints c_i(x) <= b_i (or >=),
// exact first derivatives from the problem and a limited-memory (L-BFGS) Hessian.
#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>
#include <algorithm>
#include <string>

#include "backends.hpp"

namespace quadtune {
namespace {

using Ipopt::Index;
using Ipopt::Number;

class GainNlp : public Ipopt::TNLP {
 public:
  GainNlp(TuningProblem& p, EvaluationRecorder& rec)
      : p_(p), rec_(rec), n_(p.dimension()), m_(static_cast<int>(p.constraints().size())) {}

  Ipopt::SolverReturn status = Ipopt::UNASSIGNED;

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = n_;
    m = m_;
    nnz_jac_g = n_ * m_;  // dense
    nnz_h_lag = 0;        // limited-memory Hessian
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index, Number* x_l, Number* x_u, Index, Number* g_l, Number* g_u) override {
    const std::vector<double> lo = p_.lower(), hi = p_.upper();
    std::copy(lo.begin(), lo.end(), x_l);
    std::copy(hi.begin(), hi.end(), x_u);
    const auto& specs = p_.constraints();
    for (int i = 0; i < m_; ++i) {
      g_l[i] = specs[i].at_most ? -2e19 : specs[i].bound;
      g_u[i] = specs[i].at_most ? specs[i].bound : 2e19;
    }
    return true;
  }

  bool get_starting_point(Index, bool, Number* x, bool, Number*, Number*, Index, bool,
                          Number*) override {
    const std::vector<double> s = p_.start(), lo = p_.lower(), hi = p_.upper();
    for (int i = 0; i < n_; ++i) x[i] = std::clamp(s[i], lo[i], hi[i]);
    return true;
  }

  bool eval_f(Index, const Number* x, bool, Number& f) override {
    if (rec_.should_stop()) return false;
    f = rec_.cost(x, nullptr);
    return true;
  }

  bool eval_grad_f(Index, const Number* x, bool, Number* g) override {
    if (rec_.should_stop()) return false;
    p_.cost(x, g);
    return true;
  }

  bool eval_g(Index, const Number* x, bool, Index, Number* g) override {
    if (m_ > 0) p_.constraint_values(x, g, nullptr);
    return true;
  }

  bool eval_jac_g(Index, const Number* x, bool, Index, Index, Index* rows, Index* cols,
                  Number* values) override {
    if (values == nullptr) {
      for (int i = 0; i < m_; ++i)
        for (int j = 0; j < n_; ++j) rows[i * n_ + j] = i, cols[i * n_ + j] = j;
      return true;
    }
    c_.resize(m_);
    p_.constraint_values(x, c_.data(), values);  // row-major m x n, as the structure above
    return true;
  }

  bool intermediate_callback(Ipopt::AlgorithmMode, Index, Number, Number, Number, Number, Number,
                             Number, Number, Number, Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    return !rec_.should_stop();
  }

  void finalize_solution(Ipopt::SolverReturn s, Index, const Number*, const Number*, const Number*,
                         Index, const Number*, const Number*, Number, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    status = s;
  }

 private:
  TuningProblem& p_;
  EvaluationRecorder& rec_;
  int n_, m_;
  std::vector<double> c_;
};

std::string status_name(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded:
      return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level:
      return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected:
      return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Maximum_Iterations_Exceeded:
      return "Maximum_Iterations_Exceeded";
    case Ipopt::User_Requested_Stop:
      return "User_Requested_Stop";
    case Ipopt::Restoration_Failed:
      return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation:
      return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded:
      return "Maximum_CpuTime_Exceeded";
    case Ipopt::Invalid_Number_Detected:
      return "Invalid_Number_Detected";
    case Ipopt::Diverging_Iterates:
      return "Diverging_Iterates";
    default:
      return "Ipopt status " + std::to_string(static_cast<int>(s));
  }
}

}  // namespace

OptimizerResult run_ipopt(TuningProblem& p, const OptimizerOptions& o, EvaluationRecorder& rec) {
  Ipopt::SmartPtr<GainNlp> nlp = new GainNlp(p, rec);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");  // no banner
  app->Options()->SetStringValue("hessian_approximation", "limited-memory");
  app->Options()->SetStringValue("mu_strategy", "adaptive");
  app->Options()->SetNumericValue("tol", o.relative_tolerance);
  app->Options()->SetNumericValue("acceptable_tol", 10.0 * o.relative_tolerance);
  app->Options()->SetIntegerValue("max_iter", std::max(1, o.max_evaluations));
  app->Options()->SetNumericValue("bound_push", 1e-6);
  app->Options()->SetNumericValue("bound_frac", 1e-6);
  if (o.max_time_s > 0.0) app->Options()->SetNumericValue("max_cpu_time", o.max_time_s);
  if (app->Initialize() != Ipopt::Solve_Succeeded)
    return rec.result(Termination::kFailure, "Ipopt did not initialise");
  const Ipopt::ApplicationReturnStatus s = app->OptimizeTNLP(nlp);
  Termination t = Termination::kFailure;
  if (rec.should_stop())
    t = rec.stop_reason();
  else if (s == Ipopt::Solve_Succeeded || s == Ipopt::Solved_To_Acceptable_Level)
    t = Termination::kConverged;
  else if (s == Ipopt::Maximum_Iterations_Exceeded)
    t = Termination::kMaxEvaluations;
  else if (s == Ipopt::Maximum_CpuTime_Exceeded)
    t = Termination::kMaxTime;
  // A stop by the budget or an interrupt makes the callbacks refuse: Ipopt then reports that.
  const std::string message =
      rec.should_stop() ? std::string("stopped by the budget (Ipopt: ") + status_name(s) + ")"
                        : status_name(s);
  return rec.result(t, message);
}

}  // namespace quadtune
