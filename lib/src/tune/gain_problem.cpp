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

// Central-difference step in the scaled variables (the backstepping laws are double-only).
constexpr double kFdStep = 1e-4;

bool finite_nonnegative(double v) {
  return std::isfinite(v) && v >= 0.0;
}

}  // namespace

const std::vector<std::string>& constraint_quantities() {
  static const std::vector<std::string> names = {"max_tilt_deg", "saturation_fraction",
                                                 "final_position_error_m", "position_rms_m",
                                                 "yaw_rms_rad"};
  return names;
}

bool validate(const GainTuningOptions& o, std::string* why) {
  if (o.scenarios.empty()) return *why = "no scenario to tune on", false;
  double total = 0.0;
  for (const TuningScenario& s : o.scenarios) {
    if (s.scenario.kind != ScenarioKind::kQuadrotor)
      return *why = "scenario \"" + s.scenario.name +
                    "\" is a single-state example; tuning flies quadrotor scenarios",
             false;
    if (!finite_nonnegative(s.weight))
      return *why = "scenario \"" + s.scenario.name + "\": weight must be finite and >= 0", false;
    total += s.weight;
  }
  if (!(total > 0.0)) return *why = "the scenario weights sum to 0", false;
  const CostWeights& w = o.weights;
  for (double v : {w.position_itae, w.position_ise, w.position_iae, w.yaw_itae, w.yaw_ise,
                   w.yaw_iae, w.effort, w.saturation, w.max_tilt_deg})
    if (!finite_nonnegative(v)) return *why = "cost weights must be finite and >= 0", false;
  if (!(std::isfinite(w.failure_penalty) && w.failure_penalty > 0.0))
    return *why = "failure_penalty must be finite and > 0", false;
  NamedGains g = mission_gains(o.base);
  for (const GainBound& b : o.bounds) {
    if (!g.contains(b.name)) return *why = "bounds: no gain named \"" + b.name + "\"", false;
    if (!(std::isfinite(b.lower) && std::isfinite(b.upper) && b.lower <= b.upper))
      return *why = "bounds of \"" + b.name + "\": need finite lower <= upper", false;
  }
  std::set<std::string> seen;
  for (const std::string& f : o.free) {
    if (!g.contains(f)) return *why = "free: no gain named \"" + f + "\"", false;
    if (!seen.insert(f).second) return *why = "free: \"" + f + "\" is listed twice", false;
  }
  const GainProblem probe_bounds_only = [&] {
    GainTuningOptions copy = o;  // the bounds as the problem will apply them
    copy.scenarios.resize(1);
    copy.robust.samples = 0;
    copy.scaling = ScenarioScaling::kNone;
    return GainProblem(copy);
  }();
  const NamedGains start = probe_bounds_only.start_gains();
  for (const std::string& name : probe_bounds_only.free_names()) {
    const GainSpec& s = start.specs()[*start.index_of(name)];
    if (!(s.lower < s.upper))
      return *why = "gain \"" + name + "\": bounds [" + std::to_string(s.lower) + ", " +
                    std::to_string(s.upper) + "] leave the tuner no room",
             false;
    if (s.value < s.lower || s.value > s.upper)
      return *why = "gain \"" + name + "\": start " + std::to_string(s.value) +
                    " lies outside its bounds [" + std::to_string(s.lower) + ", " +
                    std::to_string(s.upper) + "]",
             false;
  }
  const RobustOptions& r = o.robust;
  if (r.samples < 0) return *why = "robust.samples must be >= 0", false;
  for (double v : {r.mass, r.inertia, r.drag, r.lift, r.rotor, r.weak_motor})
    if (!(std::isfinite(v) && v >= 0.0 && v < 1.0))
      return *why = "robust spreads and weak_motor must lie in [0, 1)", false;
  for (const ConstraintSpec& c : o.constraints) {
    const auto& q = constraint_quantities();
    MarginQuantity mq;
    const bool margin = parse_margin_quantity(c.name, &mq);
    if (std::find(q.begin(), q.end(), c.name) == q.end() && !margin)
      return *why = "constraint on unknown quantity \"" + c.name + "\"", false;
    if (margin && o.base.controller.drive.ideal_rotors)
      return *why = "constraint " + c.name + ": margins need the rotor dynamics (ideal_rotors off)",
             false;
    if (!std::isfinite(c.bound)) return *why = "constraint " + c.name + ": bound not finite", false;
  }
  if (!(o.residual_interval_s >= o.base.simulation.dt_s))
    return *why = "residual_interval_s must be at least the integration step", false;
  return true;
}

GainProblem::GainProblem(GainTuningOptions o)
    : options_(std::move(o)), square_root_(options_.variable_scale == VariableScale::kSquareRoot) {
  std::vector<GainSpec> specs = mission_gains(options_.base).specs();
  for (const GainBound& b : options_.bounds)
    for (GainSpec& s : specs)
      if (s.name == b.name) s.lower = b.lower, s.upper = b.upper;
  gains_ = NamedGains(std::move(specs));
  if (options_.free.empty()) {
    for (size_t i = 0; i < gains_.size(); ++i) free_.push_back(i);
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
    const double u = std::clamp(z[j], 0.0, 1.0);
    g.set(s.name, s.lower + (square_root_ ? u * u : u) * (s.upper - s.lower));
  }
  return g;
}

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
    std::array<PidGainJet, CascadePid::kGains> gj;
    for (size_t k = 0; k < gj.size(); ++k) gj[k] = PidGainJet(g.specs()[k].value);
    for (size_t j = 0; j < n; ++j) {
      const GainSpec& s = gains_.specs()[free_[j]];
      const double dg_dz = square_root_ ? 2.0 * std::clamp(z[j], 0.0, 1.0) : 1.0;
      gj[free_[j]].v[j] = dg_dz * (s.upper - s.lower);
    }
    const CaseFlight<PidGainJet> f = fly_pid(m, gj, layout);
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
    const PidGainJet J = weighted_cost(f.terms, options_.weights);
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
  if (jet) {
    std::array<double, CascadePid::kGains> gd;
    for (size_t k = 0; k < gd.size(); ++k) gd[k] = g.specs()[k].value;
    const CaseFlight<double> f = fly_pid(m, gd, layout);
    take_values(f.status, f.terms, f.final_position_error_m);
    out.q = flight_quantities(f);
    out.r = f.residuals;
    return out;
  }
  // Backstepping and adaptive backstepping: double through run_mission.
  Mission mm = m;
  mm.gains.clear();
  for (const GainSpec& s : g.specs()) mm.gains.emplace_back(s.name, s.value);
  if (layout) mm.simulation.log_every_steps = layout->every_steps;
  const QuadrotorRun run = run_mission(mm);
  CaseFlight<double> f;
  f.status = run.status;
  f.terms = cost_terms(run.metrics);
  f.final_position_error_m = run.metrics.final_position_error_m;
  take_values(f.status, f.terms, f.final_position_error_m);
  out.q = flight_quantities(f);
  if (layout) {
    const ResidualLayout& L = *layout;
    out.r.assign(static_cast<size_t>(L.rows * L.per_row), 0.0);
    const QuadReference& ref = m.scenario.reference;
    const size_t rows = std::min<size_t>(run.trajectory.rows(), static_cast<size_t>(L.rows));
    for (size_t k = 0; k < rows; ++k) {
      const double t = run.trajectory.at(k, 0);
      double* r = &out.r[k * L.per_row];
      int c = 0;
      if (!ref.attitude_mode) {
        r[c++] = L.position_scale * (run.trajectory.at(k, 1 + idx::x) - ref.x.value(t));
        r[c++] = L.position_scale * (run.trajectory.at(k, 1 + idx::y) - ref.y.value(t));
      }
      r[c++] = L.position_scale * (run.trajectory.at(k, 1 + idx::z) - ref.z.value(t));
      r[c++] = L.yaw_scale * wrap_angle(run.trajectory.at(k, 1 + idx::psi) - ref.psi.value(t));
    }
    // A failed run logs its last sample at the failure; the rest are unflown.
    const int flown = run.status.failed ? static_cast<int>(rows) - 1 : static_cast<int>(rows);
    if (run.status.failed) fill_failed_rows(out.r, std::max(0, flown), L);
  }
  return out;
}

std::vector<GainProblem::CaseOutput> GainProblem::fly_all(
    const std::vector<std::vector<double>>& zs, bool derivatives, bool residuals) const {
  const size_t cases = cases_.size();
  const long total = static_cast<long>(zs.size() * cases);
  std::vector<CaseOutput> out(static_cast<size_t>(total));
#pragma omp parallel for schedule(dynamic, 1)
  for (long k = 0; k < total; ++k)
    out[k] = fly(static_cast<size_t>(k) % cases, zs[static_cast<size_t>(k) / cases].data(),
                 derivatives, residuals);
  return out;
}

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
    cases = fly_all({at_}, derivatives, residuals);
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
  const std::vector<CaseOutput> all = fly_all(zs, false, false);
  out->resize(zs.size());
  GainEvaluation e;
  for (size_t c = 0; c < zs.size(); ++c) {
    aggregate(&all[c * cases_.size()], cases_.size(), &e, nullptr, nullptr);
    (*out)[c] = e.cost;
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
  if (std::find(margin_constraint_.begin(), margin_constraint_.end(), true) ==
      margin_constraint_.end())
    return;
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
  margin_values(z);  // leave the cache at z
}

LoopAnalysis GainProblem::analyze(const double* z, size_t plant) const {
  const Mission& m = cases_[plant];  // scenario 0 on that plant
  AnalysisOptions ao;
  ao.open_loop_models = false;
  ao.multiloop = needs_multiloop_;
  return analyze_mission(m, make_plant(m.vehicle, m.scenario), gains_at(z), HoverPoint{}, ao);
}

std::vector<double> GainProblem::margin_values(const double* z) {
  const size_t n = free_.size(), m = options_.constraints.size(), P = plants_.size();
  if (margin_cache_valid_ && std::equal(z, z + n, margin_at_.begin())) return margin_cache_;
  std::vector<LoopAnalysis> analyses(P);
#pragma omp parallel for schedule(dynamic, 1)
  for (long p = 0; p < static_cast<long>(P); ++p) analyses[p] = analyze(z, static_cast<size_t>(p));
  std::vector<double> out(m, std::numeric_limits<double>::quiet_NaN());
  for (size_t k = 0; k < m; ++k) {
    if (!margin_constraint_[k]) continue;
    const ConstraintSpec& spec = options_.constraints[k];
    for (size_t p = 0; p < P; ++p) {  // the worst plant binds
      const double v = margin_value(analyses[p], margin_quantity_[k]);
      if (p == 0 || (spec.at_most ? v > out[k] : v < out[k])) out[k] = v;
    }
  }
  margin_at_.assign(z, z + n);
  margin_cache_ = out;
  margin_cache_valid_ = true;
  return out;
}

}  // namespace quadtune
