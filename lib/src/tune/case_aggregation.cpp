// The cases of one point combined into J (plants: mean or worst; scenarios: normalised mean or
// worst relative cost), its gradient, and the time-domain constraints (worst case).
#include "quadtune/tune/gain_problem.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <set>
#include <stdexcept>

#include "case_flight.hpp"

namespace quadtune {

void GainProblem::aggregate(const CaseOutput* cases, size_t n_cases, GainEvaluation* e,
                            std::vector<double>* grad, std::vector<double>* constraint_jac) const {
  const size_t P = plants_.size(), S = options_.scenarios.size(), n = free_.size();
  const bool worst_plant = options_.robust.aggregate == RobustAggregate::kWorst;
  const bool worst_scenario = options_.scenario_aggregate == RobustAggregate::kWorst;
  e->cases.clear();
  e->scenario_mean.assign(S, 0.0);
  e->scenario_worst.assign(S, 0.0);
  e->scenario_relative.assign(S, 0.0);
  e->cost = 0.0;
  e->failures = 0;
  if (grad) grad->assign(n, 0.0);
  double weight_sum = 0.0;
  for (const TuningScenario& ts : options_.scenarios) weight_sum += ts.weight;
  // Each scenario's share of J per unit of its plant-aggregated cost A_s.
  std::vector<double> share(S), argmax_plant(S);
  size_t binding = 0;  // the scenario with the largest weighted relative cost
  for (size_t s = 0; s < S; ++s) {
    size_t argmax = s * P;
    for (size_t p = 0; p < P; ++p) {
      const CaseOutput& c = cases[s * P + p];
      e->cases.push_back(c.result);
      e->failures += c.result.failed ? 1 : 0;
      e->scenario_mean[s] += c.result.cost / static_cast<double>(P);
      if (c.result.cost > cases[argmax].result.cost) argmax = s * P + p;
    }
    argmax_plant[s] = static_cast<double>(argmax);
    e->scenario_worst[s] = cases[argmax].result.cost;
    const double a = worst_plant ? e->scenario_worst[s] : e->scenario_mean[s];
    e->scenario_relative[s] = a / scenario_scale_[s];
    const double w = options_.scenarios[s].weight;
    share[s] = w / scenario_scale_[s] / (normalised_ && !worst_scenario ? weight_sum : 1.0);
    if (w * e->scenario_relative[s] >
        options_.scenarios[binding].weight * e->scenario_relative[binding])
      binding = s;
  }
  if (worst_scenario) {
    for (size_t s = 0; s < S; ++s) share[s] = s == binding ? share[s] : 0.0;
    e->cost = options_.scenarios[binding].weight * e->scenario_relative[binding];
  } else {
    for (size_t s = 0; s < S; ++s)
      e->cost += share[s] * scenario_scale_[s] * e->scenario_relative[s];
  }
  if (grad) {
    for (size_t s = 0; s < S; ++s) {
      if (share[s] == 0.0) continue;
      for (size_t p = 0; p < P; ++p) {
        if (worst_plant && s * P + p != static_cast<size_t>(argmax_plant[s])) continue;
        const double f = share[s] * (worst_plant ? 1.0 : 1.0 / static_cast<double>(P));
        for (size_t j = 0; j < n; ++j) (*grad)[j] += f * cases[s * P + p].grad[j];
      }
    }
  }
  const auto& names = constraint_quantities();
  e->constraints.clear();
  if (constraint_jac) constraint_jac->assign(options_.constraints.size() * n, 0.0);
  for (size_t k = 0; k < options_.constraints.size(); ++k) {
    const ConstraintSpec& spec = options_.constraints[k];
    if (margin_constraint_[k]) {  // filled by margin_values()
      e->constraints.push_back(std::numeric_limits<double>::quiet_NaN());
      continue;
    }
    const size_t q =
        static_cast<size_t>(std::find(names.begin(), names.end(), spec.name) - names.begin());
    size_t pick = 0;  // the case that binds: the largest value (<=) or the smallest (>=)
    for (size_t i = 1; i < n_cases; ++i) {
      const double v = cases[i].q[q], best = cases[pick].q[q];
      if (spec.at_most ? v > best : v < best) pick = i;
    }
    e->constraints.push_back(cases[pick].q[q]);
    if (constraint_jac)
      for (size_t j = 0; j < n; ++j) (*constraint_jac)[k * n + j] = cases[pick].q_grad[q * n + j];
  }
}

}  // namespace quadtune
