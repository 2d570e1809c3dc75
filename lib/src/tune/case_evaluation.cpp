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
#include <type_traits>

#include "case_flight.hpp"
#include "gradient_flight.hpp"
#include "quadtune/autodiff.hpp"
#include "quadtune/sim/ensemble_mission.hpp"

namespace quadtune {

namespace {

// A case's result from its flight's status and cost terms.
CaseResult case_result(size_t scenario, size_t plant, const RunStatus& st,
                       const CostTerms<double>& terms, double final_err, const CostWeights& w,
                       double duration_s) {
  CaseResult c;
  c.scenario = scenario;
  c.plant = plant;
  c.failed = st.failed;
  c.failure_time_s = st.failure_time_s;
  c.terms = terms;
  c.final_position_error_m = final_err;
  c.position_rms_m = std::sqrt(terms.position_ise);
  c.yaw_rms_rad = std::sqrt(terms.yaw_ise);
  c.cost = st.failed ? failure_cost(w, st.failure_time_s, duration_s) : weighted_cost(terms, w);
  return c;
}

}  // namespace

GainProblem::CaseOutput GainProblem::fly(size_t i, const double* z, bool derivatives,
                                         bool residuals) const {
  const Mission& m = cases_[i];
  const ResidualLayout* layout = residuals ? &layouts_[i] : nullptr;
  const NamedGains g = gains_at(z);
  const size_t n = free_.size();
  CaseOutput out;
  auto take_values = [&](const RunStatus& st, const CostTerms<double>& terms, double final_err) {
    out.result = case_result(i / plants_.size(), i % plants_.size(), st, terms, final_err,
                             options_.weights, m.scenario.duration_s);
  };
  const bool jet = law_of(m.controller.kind, ScenarioKind::kQuadrotor).jet_gradient;
  if (jet && derivatives) {
    // Flown in the Jet of the law's own gradient (one derivative per gain of the law,
    // autodiff.hpp), in the widest kernel this processor runs (gradient_kernels.cpp).
    std::vector<double> values(g.size()), dgain_dz(n);
    for (size_t k = 0; k < values.size(); ++k) values[k] = g.specs()[k].value;
    for (size_t j = 0; j < n; ++j) {
      const GainSpec& s = gains_.specs()[free_[j]];
      dgain_dz[j] = (square_root_ ? 2.0 * std::clamp(z[j], 0.0, 1.0) : 1.0) * (s.upper - s.lower);
    }
    const size_t residuals_n = layout ? static_cast<size_t>(layout->rows * layout->per_row) : 0;
    out.grad.assign(n, 0.0);
    out.q_grad.assign(kQuantities * n, 0.0);
    out.r.assign(residuals_n, 0.0);
    out.r_jac.assign(residuals_n * n, 0.0);
    const GradientFlightRequest rq{&m,           values.data(),    values.size(),
                                   free_.data(), dgain_dz.data(),  n,
                                   layout,       &options_.weights};
    GradientFlightResult f;
    f.cost_gradient = out.grad.data();
    f.quantities = out.q.data();
    f.quantity_gradients = out.q_grad.data();
    f.residuals = out.r.data();
    f.residual_jacobian = out.r_jac.data();
    fly_gradient_case(rq, f);
    take_values(f.status, f.terms, f.final_position_error_m);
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

bool GainProblem::flies_ensembles(bool derivatives, bool residuals) const {
  const Mission& m = cases_.front();
  const bool jet = law_of(m.controller.kind, ScenarioKind::kQuadrotor).jet_gradient;
  return !(jet && derivatives) && !residuals && flies_in_lanes(m, plants_.size());
}

void GainProblem::fly_lane_group(const std::vector<size_t>& group,
                                 const std::vector<std::vector<double>>& zs,
                                 CaseOutput* out) const {
  const size_t C = cases_.size();
  // Each point's gains once, however many of its plants ride in the group.
  std::vector<NamedGains> point_gains;
  std::vector<size_t> point_of;
  for (size_t k : group) {
    if (point_of.empty() || point_of.back() != k / C) {
      point_of.push_back(k / C);
      point_gains.push_back(gains_at(zs[k / C].data()));
    }
  }
  std::vector<const Mission*> missions;
  std::vector<const NamedGains*> gains;
  for (size_t k : group) {
    missions.push_back(&cases_[k % C]);
    const size_t at =
        static_cast<size_t>(std::find(point_of.begin(), point_of.end(), k / C) - point_of.begin());
    gains.push_back(&point_gains[at]);
  }
  const std::vector<LaneFlight> lanes = fly_in_lanes(missions, gains);
  for (size_t j = 0; j < group.size(); ++j) {
    CaseFlight<double> one;
    one.status = lanes[j].status;
    one.terms = lanes[j].terms;
    one.final_position_error_m = lanes[j].final_position_error_m;
    const size_t c = group[j] % C;
    CaseOutput& o = out[group[j]];
    o.result =
        case_result(c / plants_.size(), c % plants_.size(), one.status, one.terms,
                    one.final_position_error_m, options_.weights, cases_[c].scenario.duration_s);
    o.q = flight_quantities(one);
  }
}

std::vector<GainProblem::CaseOutput> GainProblem::fly_share(
    const std::vector<std::vector<double>>& zs, bool derivatives, bool residuals, bool batch,
    const std::vector<int>* owner, int rank, std::vector<PlantMargins>* margins) const {
  const size_t cases = cases_.size(), total = zs.size() * cases;
  std::vector<CaseOutput> out(total);
  std::vector<size_t> mine;
  for (size_t k = 0; k < total; ++k)
    if (!owner || (*owner)[k] == rank) mine.push_back(k);
  // The flights' tasks: lane groups of up to kEnsembleGroup flights of one scenario
  // (lane_group_of: a rank owns whole groups), in the order of their first flight, or one
  // flight each.
  const bool lanes = flies_ensembles(derivatives, residuals) ||
                     (batch && !derivatives && !residuals && flies_in_lanes(cases_.front(), 2));
  std::vector<std::vector<size_t>> groups;
  if (lanes) {
    std::vector<size_t> group_ids;
    for (size_t k : mine) {
      const size_t id = lane_group_of(k, zs.size());
      const auto at = std::find(group_ids.begin(), group_ids.end(), id);
      if (at == group_ids.end()) {
        group_ids.push_back(id);
        groups.push_back({k});
      } else {
        groups[static_cast<size_t>(at - group_ids.begin())].push_back(k);
      }
    }
  } else {
    for (size_t k : mine) groups.push_back({k});
  }
  // The margin analyses, when asked, follow the flights in the same dynamic schedule: they fill
  // the threads a flight fewer than the threads leaves idle. Distributed, this rank's share.
  const size_t P = plants_.size();
  std::vector<size_t> analyses;
  if (margins) {
    margins->assign(zs.size(), PlantMargins(P));
    const size_t ranks = owner ? static_cast<size_t>(exchange_->size()) : 1;
    analyses = analyses_of(zs.size(), static_cast<size_t>(rank), ranks);
  }
  const long flights = static_cast<long>(groups.size());
  const long tasks = flights + static_cast<long>(analyses.size());
#pragma omp parallel for schedule(dynamic, 1)
  for (long j = 0; j < tasks; ++j) {
    if (j >= flights) {
      const size_t a = analyses[static_cast<size_t>(j - flights)];
      (*margins)[a / P][a % P] = plant_margin_values(zs[a / P].data(), a % P);
      continue;
    }
    const std::vector<size_t>& g = groups[static_cast<size_t>(j)];
    if (g.size() == 1 && (!lanes || !batch))
      out[g[0]] = fly(g[0] % cases, zs[g[0] / cases].data(), derivatives, residuals);
    else
      fly_lane_group(g, zs, out.data());
  }
  return out;
}

}  // namespace quadtune
