// One tuning case (scenario × plant) flown at a point — by Jet for a law with exact gradients,
// in double otherwise — and a process's share of the cases of many points in parallel (OpenMP,
// fixed order; case_distribution.cpp spreads them over processes).
#include "quadtune/tune/gain_problem.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <set>
#include <stdexcept>

#include "case_flight.hpp"
#include "quadtune/autodiff.hpp"

namespace quadtune {

GainProblem::CaseOutput GainProblem::fly(size_t i, const double* z, bool derivatives,
                                         bool residuals) const {
  const Mission& m = cases_[i];
  const ResidualLayout* layout = residuals ? &layouts_[i] : nullptr;
  const NamedGains g = gains_at(z);
  const size_t n = free_.size();
  CaseOutput out;
  out.result.scenario = i / plants_.size();
  out.result.plant = i % plants_.size();
  auto take_values = [&](const RunStatus& st, const CostTerms<double>& terms, double final_err) {
    CaseResult& c = out.result;
    c.failed = st.failed;
    c.failure_time_s = st.failure_time_s;
    c.terms = terms;
    c.final_position_error_m = final_err;
    c.position_rms_m = std::sqrt(terms.position_ise);
    c.yaw_rms_rad = std::sqrt(terms.yaw_ise);
    c.cost = st.failed ? failure_cost(options_.weights, st.failure_time_s, m.scenario.duration_s)
                       : weighted_cost(terms, options_.weights);
  };
  const bool jet = law_of(m.controller.kind, ScenarioKind::kQuadrotor).jet_gradient;
  if (jet && derivatives) {
    // Every gain a Jet; the free ones carry the derivative direction dg/dz.
    std::vector<GainJet> gj(g.size());
    for (size_t k = 0; k < gj.size(); ++k) gj[k] = GainJet(g.specs()[k].value);
    for (size_t j = 0; j < n; ++j) {
      const GainSpec& s = gains_.specs()[free_[j]];
      const double dg_dz = square_root_ ? 2.0 * std::clamp(z[j], 0.0, 1.0) : 1.0;
      gj[free_[j]].v[j] = dg_dz * (s.upper - s.lower);
    }
    const CaseFlight<GainJet> f = fly_case<GainJet>(m, gj, layout);
    CostTerms<double> terms;
    terms.position_itae = f.terms.position_itae.a;
    terms.position_ise = f.terms.position_ise.a;
    terms.position_iae = f.terms.position_iae.a;
    terms.yaw_itae = f.terms.yaw_itae.a;
    terms.yaw_ise = f.terms.yaw_ise.a;
    terms.yaw_iae = f.terms.yaw_iae.a;
    terms.effort = f.terms.effort.a;
    terms.saturation = f.terms.saturation;
    terms.max_tilt_deg = f.terms.max_tilt_deg.a;
    take_values(f.status, terms, f.final_position_error_m.a);
    const GainJet J = weighted_cost(f.terms, options_.weights);
    out.grad.assign(n, 0.0);
    if (!f.status.failed)
      for (size_t j = 0; j < n; ++j) out.grad[j] = J.v[j];
    const auto q = flight_quantities(f);
    out.q_grad.assign(kQuantities * n, 0.0);
    for (int k = 0; k < kQuantities; ++k) {
      out.q[k] = q[k].a;
      for (size_t j = 0; j < n; ++j) out.q_grad[k * n + j] = q[k].v[j];
    }
    if (layout) {
      out.r.resize(f.residuals.size());
      out.r_jac.assign(f.residuals.size() * n, 0.0);
      for (size_t k = 0; k < f.residuals.size(); ++k) {
        out.r[k] = f.residuals[k].a;
        for (size_t j = 0; j < n; ++j) out.r_jac[k * n + j] = f.residuals[k].v[j];
      }
    }
    return out;
  }
  std::vector<double> gd(g.size());
  for (size_t k = 0; k < gd.size(); ++k) gd[k] = g.specs()[k].value;
  const CaseFlight<double> f = fly_case<double>(m, gd, layout);
  take_values(f.status, f.terms, f.final_position_error_m);
  out.q = flight_quantities(f);
  out.r = f.residuals;
  return out;
}

std::vector<GainProblem::CaseOutput> GainProblem::fly_share(
    const std::vector<std::vector<double>>& zs, bool derivatives, bool residuals,
    const std::vector<int>* owner, int rank) const {
  const size_t cases = cases_.size(), total = zs.size() * cases;
  std::vector<CaseOutput> out(total);
  std::vector<size_t> mine;
  for (size_t k = 0; k < total; ++k)
    if (!owner || (*owner)[k] == rank) mine.push_back(k);
#pragma omp parallel for schedule(dynamic, 1)
  for (long j = 0; j < static_cast<long>(mine.size()); ++j) {
    const size_t k = mine[static_cast<size_t>(j)];
    out[k] = fly(k % cases, zs[k / cases].data(), derivatives, residuals);
  }
  return out;
}

}  // namespace quadtune
