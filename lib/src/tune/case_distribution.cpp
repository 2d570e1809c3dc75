// The cases of an evaluation spread over processes (tune/flight_exchange.hpp): rank 0 sends the
// job (the points, what to compute and which rank flies which flight), every rank flies its
// flights and sends back their outputs packed as doubles, in flight order; rank 0 unpacks them
// into their places. Every rank runs the same binary on the same job, so a flight's output does
// not depend on where it flew, and the assignment only decides how long the evaluation takes.
//
// The assignment balances the ranks by the longest-processing-time rule (Graham 1969: at most
// 4/3 of the optimum) on each flight's predicted cost: the simulated time the same case flew at
// the previous evaluation (a failed flight stops early and costs less); the full duration
// before the first. The margin constraints' analyses at hover (one per point and plant) go in
// turn (analyses_of), in the same job as the flights, so that one exchange serves a whole
// batch; a single point's analyses alone (plant_margins) likewise.
#include <algorithm>
#include <cstring>
#include <limits>
#include <numeric>
#include <type_traits>

#include "quadtune/tune/gain_problem.hpp"

namespace quadtune {
namespace {

static_assert(std::is_trivially_copyable_v<CaseResult>, "CaseResult travels as bytes");
// What rank 0 asks of the others (the first value of a job; an empty job releases them).
constexpr double kFlightsJob = 0.0, kMarginsJob = 1.0, kValidationJob = 2.0;
constexpr size_t kResultDoubles = (sizeof(CaseResult) + sizeof(double) - 1) / sizeof(double);

void append(std::vector<double>& buf, const std::vector<double>& v) {
  buf.push_back(static_cast<double>(v.size()));
  buf.insert(buf.end(), v.begin(), v.end());
}

const double* take(const double* p, const double* end, std::vector<double>& v) {
  if (p >= end) throw std::runtime_error("flight exchange: short part");
  const size_t n = static_cast<size_t>(*p++);
  if (static_cast<size_t>(end - p) < n) throw std::runtime_error("flight exchange: short part");
  v.assign(p, p + n);
  return p + n;
}

}  // namespace

std::vector<int> GainProblem::assign_flights(size_t points) const {
  const size_t cases = cases_.size(), total = points * cases;
  const int size = exchange_->size();
  std::vector<double> cost(total);
  for (size_t k = 0; k < total; ++k)
    cost[k] =
        case_cost_s_.empty() ? cases_[k % cases].scenario.duration_s : case_cost_s_[k % cases];
  // Whole ensemble groups go to one rank (their flights share one ensemble flight), the most
  // expensive first to the least loaded rank.
  size_t groups = 0;
  for (size_t k = 0; k < total; ++k) groups = std::max(groups, lane_group_of(k, points) + 1);
  std::vector<double> group_cost(groups, 0.0);
  for (size_t k = 0; k < total; ++k) group_cost[lane_group_of(k, points)] += cost[k];
  std::vector<size_t> order(groups);
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return group_cost[a] > group_cost[b]; });
  std::vector<double> load(static_cast<size_t>(size), 0.0);
  std::vector<int> group_owner(groups, 0);
  for (size_t g : order) {
    const size_t r = static_cast<size_t>(std::min_element(load.begin(), load.end()) - load.begin());
    group_owner[g] = static_cast<int>(r);
    load[r] += group_cost[g];
  }
  std::vector<int> owner(total, 0);
  for (size_t k = 0; k < total; ++k) owner[k] = group_owner[lane_group_of(k, points)];
  return owner;
}

std::vector<GainProblem::CaseOutput> GainProblem::fly_all(
    const std::vector<std::vector<double>>& zs, bool derivatives, bool residuals, bool batch,
    std::vector<PlantMargins>* margins) const {
  if (!distributed()) return fly_share(zs, derivatives, residuals, batch, nullptr, 0, margins);
  const size_t n = free_.size();
  const std::vector<int> owner = assign_flights(zs.size());
  // The job: flights, derivatives, residuals, batch, margins, the number of points, the points,
  // each flight's rank.
  std::vector<double> job = {kFlightsJob,           derivatives ? 1.0 : 0.0,
                             residuals ? 1.0 : 0.0, batch ? 1.0 : 0.0,
                             margins ? 1.0 : 0.0,   static_cast<double>(zs.size())};
  for (const std::vector<double>& z : zs) job.insert(job.end(), z.begin(), z.begin() + n);
  job.insert(job.end(), owner.begin(), owner.end());
  exchange_->broadcast(job);
  std::vector<CaseOutput> out = fly_share(zs, derivatives, residuals, batch, &owner, 0, margins);
  const std::vector<std::vector<double>> parts = exchange_->gather({});
  const size_t P = plants_.size(), m = options_.constraints.size();
  for (size_t r = 1; r < parts.size(); ++r) {
    const double *p = parts[r].data(), *end = p + parts[r].size();
    for (size_t k = 0; k < out.size(); ++k) {
      if (owner[k] != static_cast<int>(r)) continue;
      CaseOutput& c = out[k];
      if (static_cast<size_t>(end - p) < kResultDoubles + c.q.size())
        throw std::runtime_error("flight exchange: short part");
      std::memcpy(static_cast<void*>(&c.result), p, sizeof(CaseResult));
      p += kResultDoubles;
      std::memcpy(c.q.data(), p, sizeof(double) * c.q.size());
      p += c.q.size();
      p = take(p, end, c.grad);
      p = take(p, end, c.q_grad);
      p = take(p, end, c.r);
      p = take(p, end, c.r_jac);
    }
    if (!margins) continue;
    for (size_t a : analyses_of(zs.size(), r, parts.size())) {
      if (static_cast<size_t>(end - p) < m) throw std::runtime_error("flight exchange: short part");
      (*margins)[a / P][a % P].assign(p, p + m);
      p += m;
    }
  }
  // What each case flew this time predicts its cost at the next evaluation.
  const size_t cases = cases_.size();
  case_cost_s_.resize(cases);
  for (size_t k = 0; k < out.size(); ++k) {
    const CaseResult& c = out[k].result;
    case_cost_s_[k % cases] = c.failed ? c.failure_time_s : cases_[k % cases].scenario.duration_s;
  }
  return out;
}

GainProblem::PlantMargins GainProblem::plant_margins(const double* z) const {
  const size_t P = plants_.size(), m = options_.constraints.size();
  const bool spread = distributed();
  const size_t rank = spread ? static_cast<size_t>(exchange_->rank()) : 0,
               size = spread ? static_cast<size_t>(exchange_->size()) : 1;
  if (spread && rank == 0) {
    std::vector<double> job = {kMarginsJob};
    job.insert(job.end(), z, z + free_.size());
    exchange_->broadcast(job);
  }
  // This process's share of the plants (the analyses of one point), each analysed at hover.
  std::vector<std::vector<double>> out(P);
  const std::vector<size_t> mine = analyses_of(1, rank, size);
#pragma omp parallel for schedule(dynamic, 1)
  for (long j = 0; j < static_cast<long>(mine.size()); ++j) {
    const size_t p = mine[static_cast<size_t>(j)];
    out[p] = plant_margin_values(z, p);
  }
  if (!spread) return out;
  std::vector<double> part;
  for (size_t p : mine) part.insert(part.end(), out[p].begin(), out[p].end());
  const std::vector<std::vector<double>> parts = exchange_->gather(part);
  for (size_t r = 1; r < parts.size(); ++r) {
    const std::vector<size_t> theirs = analyses_of(1, r, size);
    if (parts[r].size() != m * theirs.size())
      throw std::runtime_error("flight exchange: short margins part");
    const double* q = parts[r].data();
    for (size_t p : theirs) {
      out[p].assign(q, q + m);
      q += m;
    }
  }
  return out;
}

void GainProblem::serve() {
  if (!exchange_ || exchange_->rank() == 0) return;
  const size_t n = free_.size(), cases = cases_.size();
  const int rank = exchange_->rank();
  for (;;) {
    std::vector<double> job;
    exchange_->broadcast(job);
    if (job.empty()) return;  // released
    if (job[0] == kMarginsJob) {
      if (job.size() != 1 + n) throw std::runtime_error("flight exchange: bad margins job");
      plant_margins(job.data() + 1);
      continue;
    }
    if (job[0] == kValidationJob) {
      if (job.size() != 2 + n || job[1] != static_cast<double>(validation_.size()))
        throw std::runtime_error("flight exchange: bad validation job");
      validate(job.data() + 2);
      continue;
    }
    constexpr size_t kHead = 6;
    if (job.size() < kHead) throw std::runtime_error("flight exchange: bad job");
    const bool derivatives = job[1] != 0.0, residuals = job[2] != 0.0, batch = job[3] != 0.0,
               with_margins = job[4] != 0.0;
    const size_t points = static_cast<size_t>(job[5]);
    if (job.size() != kHead + points * (n + cases))
      throw std::runtime_error("flight exchange: bad job");
    std::vector<std::vector<double>> zs(points);
    for (size_t i = 0; i < points; ++i)
      zs[i].assign(job.begin() + kHead + static_cast<long>(i * n),
                   job.begin() + kHead + static_cast<long>((i + 1) * n));
    const std::vector<int> owner(job.begin() + kHead + static_cast<long>(points * n), job.end());
    std::vector<PlantMargins> margins;
    const std::vector<CaseOutput> out = fly_share(zs, derivatives, residuals, batch, &owner, rank,
                                                  with_margins ? &margins : nullptr);
    std::vector<double> part;
    for (size_t k = 0; k < out.size(); ++k) {
      if (owner[k] != rank) continue;
      const CaseOutput& c = out[k];
      const size_t at = part.size();
      part.resize(at + kResultDoubles, 0.0);
      std::memcpy(part.data() + at, &c.result, sizeof(CaseResult));
      part.insert(part.end(), c.q.begin(), c.q.end());
      append(part, c.grad);
      append(part, c.q_grad);
      append(part, c.r);
      append(part, c.r_jac);
    }
    const size_t P = plants_.size(), size = static_cast<size_t>(exchange_->size());
    if (with_margins)
      for (size_t a : analyses_of(points, static_cast<size_t>(rank), size))
        part.insert(part.end(), margins[a / P][a % P].begin(), margins[a / P][a % P].end());
    exchange_->gather(part);
  }
}

void GainProblem::set_validation(std::vector<Scenario> scenarios, ValidationOptions o) {
  validation_ = std::move(scenarios);
  validation_options_ = o;
}

std::vector<ScenarioValidation> GainProblem::validate(const double* z) {
  const bool spread = distributed();
  if (spread && exchange_->rank() == 0) {
    // The scenario count lets every rank check it holds the same validation.
    std::vector<double> job = {kValidationJob, static_cast<double>(validation_.size())};
    job.insert(job.end(), z, z + free_.size());
    exchange_->broadcast(job);
  }
  ValidationOptions o = validation_options_;
  o.exchange = spread ? exchange_ : nullptr;
  return validate_gains(options_.base, plants_, validation_, gains_, gains_at(z), o);
}

void GainProblem::release() {
  if (!exchange_ || exchange_->rank() != 0 || exchange_->size() == 1 || released_) return;
  std::vector<double> stop;
  exchange_->broadcast(stop);
  released_ = true;
}

GainProblem::~GainProblem() {
  release();
}

}  // namespace quadtune
