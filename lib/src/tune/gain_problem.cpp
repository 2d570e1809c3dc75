#include "quadtune/tune/gain_problem.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <optional>
#include <set>
#include <stdexcept>

#include "case_flight.hpp"
#include "quadtune/autodiff.hpp"
#include "quadtune/tune/margin_constraints.hpp"

namespace quadtune {

namespace {

// Central-difference step in the scaled variables, for what has no Jet path (the margin
// constraints; a law registered without jet_gradient).
constexpr double kFdStep = 1e-4;

}  // namespace

GainProblem::GainProblem(GainTuningOptions o)
    : options_(std::move(o)), square_root_(options_.variable_scale == VariableScale::kSquareRoot) {
  std::vector<GainSpec> specs = mission_gains(options_.base).specs();
  for (const GainBound& b : options_.bounds)
    for (GainSpec& s : specs)
      if (s.name == b.name) s.lower = b.lower, s.upper = b.upper;
  gains_ = NamedGains(std::move(specs));
  if (options_.free.empty()) {
    // Every gain the bounds leave room for; one with equal bounds is a parameter held fixed
    // (a flight stack's rate limit, say).
    for (size_t i = 0; i < gains_.size(); ++i)
      if (gains_.specs()[i].lower < gains_.specs()[i].upper) free_.push_back(i);
  } else {
    for (const std::string& f : options_.free) {
      const std::optional<size_t> i = gains_.index_of(f);
      // Misuse (validate() rejects it at the edge): fail loudly, never index with garbage.
      if (!i) throw std::invalid_argument("GainProblem: no gain named \"" + f + "\"");
      free_.push_back(*i);
    }
  }
  for (size_t i : free_) free_names_.push_back(gains_.specs()[i].name);
  start_ = variables_of(gains_);
  for (const ConstraintSpec& c : options_.constraints) {
    MarginQuantity q;
    const bool margin = parse_margin_quantity(c.name, &q);
    margin_constraint_.push_back(margin);
    margin_quantity_.push_back(q);
    needs_multiloop_ = needs_multiloop_ || (margin && q.kind == MarginQuantity::Kind::kMultiloop);
    needs_disk_margin_ =
        needs_disk_margin_ || (margin && q.kind == MarginQuantity::Kind::kLoop &&
                               q.metric == MarginQuantity::Metric::kDiskMarginAlpha);
  }
  plants_ = sample_plants(options_.robust);
  const CostWeights& w = options_.weights;
  const double pos_w = w.position_itae + w.position_ise + w.position_iae;
  const double yaw_w = w.yaw_itae + w.yaw_ise + w.yaw_iae;
  const double dt = options_.base.simulation.dt_s;
  for (const TuningScenario& ts : options_.scenarios) {
    for (const PlantSample& p : plants_) {
      Mission m = options_.base;
      m.scenario = perturbed(ts.scenario, p);
      m.simulation.log_every_steps = 0;
      cases_.push_back(std::move(m));
      ResidualLayout L;
      L.every_steps = std::max(1, static_cast<int>(std::lround(options_.residual_interval_s / dt)));
      const long steps = std::lround(ts.scenario.duration_s / dt);
      L.rows = static_cast<int>((steps + L.every_steps - 1) / L.every_steps);
      L.per_row = ts.scenario.reference.attitude_mode ? 2 : 4;
      const double weight = ts.weight / static_cast<double>(plants_.size());
      const double sample = weight * L.every_steps * dt / ts.scenario.duration_s;
      L.position_scale = std::sqrt(sample * pos_w);
      L.yaw_scale = std::sqrt(sample * yaw_w);
      L.failed_position_error_m = options_.base.simulation.max_position_error_m;
      residual_offset_.push_back(num_residuals_);
      num_residuals_ += L.rows * L.per_row;
      layouts_.push_back(L);
    }
  }
  scenario_scale_.assign(options_.scenarios.size(), 1.0);
  normalised_ = options_.scaling == ScenarioScaling::kStart ||
                (options_.scaling == ScenarioScaling::kAuto && options_.scenarios.size() > 1);
  if (!normalised_) return;
  // A_s at the start: one evaluation of every case (a scenario the start flies perfectly,
  // A_s = 0, keeps the scale 1).
  GainEvaluation at_start;
  const std::vector<CaseOutput> start_cases = fly_all({start_}, false, false);
  aggregate(start_cases.data(), start_cases.size(), &at_start, nullptr, nullptr);
  double weight_sum = 0.0;
  for (const TuningScenario& ts : options_.scenarios) weight_sum += ts.weight;
  for (size_t s = 0; s < options_.scenarios.size(); ++s) {
    const double a = at_start.scenario_relative[s];
    scenario_scale_[s] = a > 0.0 ? a : 1.0;
    // Least-squares form: Σ r² of scenario s becomes its share of the normalised mean.
    const double f = std::sqrt(1.0 / (scenario_scale_[s] * weight_sum));
    for (size_t p = 0; p < plants_.size(); ++p) {
      ResidualLayout& L = layouts_[s * plants_.size() + p];
      L.position_scale *= f;
      L.yaw_scale *= f;
    }
  }
}

std::vector<double> GainProblem::variables_of(const NamedGains& g) const {
  std::vector<double> z;
  for (size_t i : free_) {
    const GainSpec& s = gains_.specs()[i];
    const double u = std::max(0.0, (g.get(s.name) - s.lower) / (s.upper - s.lower));
    z.push_back(square_root_ ? std::sqrt(u) : u);
  }
  return z;
}

NamedGains GainProblem::gains_at(const double* z) const {
  NamedGains g = gains_;
  for (size_t j = 0; j < free_.size(); ++j) {
    const GainSpec& s = gains_.specs()[free_[j]];
    // A coordinate at the start flies the start's gain as given (when within its bounds): the
    // scale and back can move a gain by an ulp.
    if (j < start_.size() && z[j] == start_[j] && s.value >= s.lower && s.value <= s.upper)
      continue;
    const double u = std::clamp(z[j], 0.0, 1.0);
    g.set(s.name, s.lower + (square_root_ ? u * u : u) * (s.upper - s.lower));
  }
  return g;
}

void GainProblem::ensure(const double* z, bool derivatives, bool residuals) {
  const size_t n = free_.size();
  const bool same = have_values_ && std::equal(z, z + n, at_.begin());
  if (same && (!derivatives || have_derivatives_) && (!residuals || have_residuals_)) return;
  // Recompute what is asked, and keep what was already there at the same point.
  derivatives = derivatives || (same && have_derivatives_);
  residuals = residuals || (same && have_residuals_);
  at_.assign(z, z + n);
  std::vector<CaseOutput> cases;
  const bool exact = exact_gradient();
  if (!derivatives || exact) {
    // The margin constraints' analyses at z run beside the flights (constrained back ends ask
    // for them at every point).
    std::vector<PlantMargins> margins;
    const bool with_margins =
        has_margin_constraints() && !(margin_cache_valid_ && at_ == margin_at_);
    cases = fly_all({at_}, derivatives, residuals, false, with_margins ? &margins : nullptr);
    if (with_margins) cache_margins(at_.data(), worst_margins(margins[0]));
  } else {
    // Central differences: the point itself and 2n neighbours, all cases, in one parallel batch.
    std::vector<std::vector<double>> zs(1 + 2 * n, at_);
    std::vector<double> step(n);
    for (size_t j = 0; j < n; ++j) {
      zs[1 + 2 * j][j] = std::min(1.0, at_[j] + kFdStep);
      zs[2 + 2 * j][j] = std::max(0.0, at_[j] - kFdStep);
      step[j] = zs[1 + 2 * j][j] - zs[2 + 2 * j][j];
    }
    std::vector<CaseOutput> all = fly_all(zs, false, residuals);
    const size_t C = cases_.size();
    cases.assign(all.begin(), all.begin() + static_cast<long>(C));
    for (size_t i = 0; i < C; ++i) {
      CaseOutput& c = cases[i];
      c.grad.assign(n, 0.0);
      c.q_grad.assign(kQuantities * n, 0.0);
      if (residuals) c.r_jac.assign(c.r.size() * n, 0.0);
      for (size_t j = 0; j < n; ++j) {
        const CaseOutput& up = all[(1 + 2 * j) * C + i];
        const CaseOutput& down = all[(2 + 2 * j) * C + i];
        c.grad[j] = (up.result.cost - down.result.cost) / step[j];
        for (int k = 0; k < kQuantities; ++k) c.q_grad[k * n + j] = (up.q[k] - down.q[k]) / step[j];
        if (residuals)
          for (size_t k = 0; k < c.r.size(); ++k)
            c.r_jac[k * n + j] = (up.r[k] - down.r[k]) / step[j];
      }
    }
  }
  aggregate(cases.data(), cases.size(), &eval_, derivatives ? &grad_ : nullptr,
            derivatives ? &constraint_jac_ : nullptr);
  if (residuals) {
    r_.assign(static_cast<size_t>(num_residuals_), 0.0);
    if (derivatives) rj_.assign(static_cast<size_t>(num_residuals_) * n, 0.0);
    for (size_t i = 0; i < cases.size(); ++i) {
      std::copy(cases[i].r.begin(), cases[i].r.end(), r_.begin() + residual_offset_[i]);
      if (derivatives)
        std::copy(cases[i].r_jac.begin(), cases[i].r_jac.end(),
                  rj_.begin() + static_cast<long>(residual_offset_[i] * n));
    }
  }
  have_values_ = true;
  have_derivatives_ = derivatives;
  have_residuals_ = residuals;
  have_residual_jacobian_ = residuals && derivatives;
}

GainEvaluation GainProblem::evaluate(const double* z) {
  ensure(z, false, false);
  return eval_;
}

double GainProblem::cost(const double* z, double* gradient) {
  ensure(z, gradient != nullptr, false);
  if (gradient) std::copy(grad_.begin(), grad_.end(), gradient);
  return eval_.cost;
}

void GainProblem::cost_batch(const std::vector<std::vector<double>>& zs, std::vector<double>* out) {
  evaluate_batch(zs, out, nullptr);
}

void GainProblem::evaluate_batch(const std::vector<std::vector<double>>& zs,
                                 std::vector<double>* costs, std::vector<double>* constraints) {
  const size_t m = options_.constraints.size();
  const bool with_margins = constraints && has_margin_constraints();
  std::vector<PlantMargins> plant;  // [point][plant][constraint]: the margins at hover
  const std::vector<CaseOutput> all =
      fly_all(zs, false, false, true, with_margins ? &plant : nullptr);
  costs->resize(zs.size());
  if (constraints) constraints->assign(zs.size() * m, 0.0);
  GainEvaluation e;
  for (size_t c = 0; c < zs.size(); ++c) {
    aggregate(&all[c * cases_.size()], cases_.size(), &e, nullptr, nullptr);
    (*costs)[c] = e.cost;
    if (constraints && m > 0)
      std::copy(e.constraints.begin(), e.constraints.end(),
                constraints->begin() + static_cast<long>(c * m));
  }
  if (!with_margins) return;
  const size_t N = zs.size();
  for (size_t c = 0; c < N; ++c) {
    const std::vector<double> w = worst_margins(plant[c]);
    for (size_t k = 0; k < m; ++k)
      if (margin_constraint_[k]) (*constraints)[c * m + k] = w[k];
  }
}

void GainProblem::residuals(const double* z, double* r, double* jacobian) {
  ensure(z, jacobian != nullptr, true);
  std::copy(r_.begin(), r_.end(), r);
  if (jacobian) std::copy(rj_.begin(), rj_.end(), jacobian);
}

void GainProblem::constraint_values(const double* z, double* c, double* jacobian) {
  ensure(z, jacobian != nullptr, false);
  std::copy(eval_.constraints.begin(), eval_.constraints.end(), c);
  if (jacobian) std::copy(constraint_jac_.begin(), constraint_jac_.end(), jacobian);
  if (!has_margin_constraints()) return;
  const size_t n = free_.size(), m = options_.constraints.size();
  const std::vector<double> v = margin_values(z);
  for (size_t k = 0; k < m; ++k)
    if (margin_constraint_[k]) c[k] = v[k];
  if (!jacobian) return;
  // Central differences of the margins in the scaled gains (the eigen- and frequency analysis is
  // double only); 2n analyses per plant.
  for (size_t j = 0; j < n; ++j) {
    std::vector<double> up(z, z + n), down(z, z + n);
    up[j] = std::min(1.0, z[j] + kFdStep);
    down[j] = std::max(0.0, z[j] - kFdStep);
    const std::vector<double> vu = margin_values(up.data()), vd = margin_values(down.data());
    for (size_t k = 0; k < m; ++k)
      if (margin_constraint_[k]) jacobian[k * n + j] = (vu[k] - vd[k]) / (up[j] - down[j]);
  }
  cache_margins(z, v);  // leave the cache at z: its values, not analysed again
}

LoopAnalysis GainProblem::analyze(const double* z, size_t plant) const {
  return analyze(z, plant, false);
}

LoopAnalysis GainProblem::analyze(const double* z, size_t plant, bool limits_only) const {
  const Mission& m = cases_[plant];  // scenario 0 on that plant
  AnalysisOptions ao;
  ao.open_loop_models = false;
  ao.multiloop = needs_multiloop_;
  ao.margins.disk_margin = !limits_only || needs_disk_margin_;
  return analyze_mission(m, make_plant(m.vehicle, m.scenario), gains_at(z), HoverPoint{}, ao);
}

std::vector<double> GainProblem::plant_margin_values(const double* z, size_t p) const {
  const size_t m = options_.constraints.size();
  const LoopAnalysis a = analyze(z, p, true);
  std::vector<double> v(m, std::numeric_limits<double>::quiet_NaN());
  for (size_t k = 0; k < m; ++k)
    if (margin_constraint_[k]) v[k] = margin_value(a, margin_quantity_[k]);
  return v;
}

std::vector<double> GainProblem::margin_values(const double* z) {
  const size_t n = free_.size();
  if (margin_cache_valid_ && std::equal(z, z + n, margin_at_.begin())) return margin_cache_;
  cache_margins(z, worst_margins(plant_margins(z)));
  return margin_cache_;
}

void GainProblem::cache_margins(const double* z, std::vector<double> values) {
  margin_at_.assign(z, z + free_.size());
  margin_cache_ = std::move(values);
  margin_cache_valid_ = true;
}

std::vector<double> GainProblem::worst_margins(
    const std::vector<std::vector<double>>& plant) const {
  const size_t m = options_.constraints.size();
  std::vector<double> out(m, std::numeric_limits<double>::quiet_NaN());
  for (size_t k = 0; k < m; ++k) {
    if (!margin_constraint_[k]) continue;
    const ConstraintSpec& spec = options_.constraints[k];
    for (size_t p = 0; p < plant.size(); ++p) {  // the worst plant binds
      const double v = plant[p][k];
      if (p == 0 || (spec.at_most ? v > out[k] : v < out[k])) out[k] = v;
    }
  }
  return out;
}

}  // namespace quadtune
