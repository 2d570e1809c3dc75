// The cases of an evaluation spread over processes (tune/flight_exchange.hpp): rank 0 sends the
// job (the points and what to compute), every rank flies k ≡ rank (mod size) and sends back
// its outputs packed as doubles, in k order; rank 0 unpacks them into their places. Every rank
// runs the same binary on the same job, so a case's output does not depend on where it flew.
#include <cstring>
#include <type_traits>

#include "quadtune/tune/gain_problem.hpp"

namespace quadtune {
namespace {

static_assert(std::is_trivially_copyable_v<CaseResult>, "CaseResult travels as bytes");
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

std::vector<GainProblem::CaseOutput> GainProblem::fly_all(
    const std::vector<std::vector<double>>& zs, bool derivatives, bool residuals) const {
  if (!exchange_ || exchange_->size() == 1 || released_)
    return fly_share(zs, derivatives, residuals, 0, 1);
  const size_t n = free_.size(), size = static_cast<size_t>(exchange_->size());
  // The job: derivatives, residuals, the number of points, then the points.
  std::vector<double> job = {derivatives ? 1.0 : 0.0, residuals ? 1.0 : 0.0,
                             static_cast<double>(zs.size())};
  for (const std::vector<double>& z : zs) job.insert(job.end(), z.begin(), z.begin() + n);
  exchange_->broadcast(job);
  std::vector<CaseOutput> out = fly_share(zs, derivatives, residuals, 0, size);
  const std::vector<std::vector<double>> parts = exchange_->gather({});
  for (size_t r = 1; r < parts.size(); ++r) {
    const double *p = parts[r].data(), *end = p + parts[r].size();
    for (size_t k = r; k < out.size(); k += size) {
      CaseOutput& c = out[k];
      if (static_cast<size_t>(end - p) < kResultDoubles + c.q.size())
        throw std::runtime_error("flight exchange: short part");
      std::memcpy(&c.result, p, sizeof(CaseResult));
      p += kResultDoubles;
      std::memcpy(c.q.data(), p, sizeof(double) * c.q.size());
      p += c.q.size();
      p = take(p, end, c.grad);
      p = take(p, end, c.q_grad);
      p = take(p, end, c.r);
      p = take(p, end, c.r_jac);
    }
  }
  return out;
}

void GainProblem::serve() {
  if (!exchange_ || exchange_->rank() == 0) return;
  const size_t n = free_.size(), rank = static_cast<size_t>(exchange_->rank()),
               size = static_cast<size_t>(exchange_->size());
  for (;;) {
    std::vector<double> job;
    exchange_->broadcast(job);
    if (job.empty()) return;  // released
    const bool derivatives = job[0] != 0.0, residuals = job[1] != 0.0;
    std::vector<std::vector<double>> zs(static_cast<size_t>(job[2]));
    for (size_t i = 0; i < zs.size(); ++i)
      zs[i].assign(job.begin() + 3 + static_cast<long>(i * n),
                   job.begin() + 3 + static_cast<long>((i + 1) * n));
    const std::vector<CaseOutput> out = fly_share(zs, derivatives, residuals, rank, size);
    std::vector<double> part;
    for (size_t k = rank; k < out.size(); k += size) {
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
    exchange_->gather(part);
  }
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
