// Several derivative-free NLopt searches run at once, each in its own thread, their points
// evaluated together: each search's objective (and constraint) call hands its point to the
// coordinator and waits; once every search still running has a point waiting, the coordinator
// evaluates them as one batch (TuningProblem::evaluate_batch, in search order) and hands each
// its values. A search that ends while budget remains may be followed in its slot by another
// (the caller's refill), so that the batch stays full. A search's sequence of points depends
// only on its own values, a refill's start only on the values so far (it is chosen while every
// other search waits), and a batch only on which searches are running, so the result is the
// same on every run.
#include <algorithm>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <nlopt.hpp>
#include <thread>

#include "backends.hpp"

namespace quadtune {
namespace {

class Lockstep {
 public:
  Lockstep(size_t searches, size_t m) : slots_(searches), m_(m) {}

  // Search i's values at x: false when the budget is spent or an interrupt arrived.
  bool evaluate(size_t i, const double* x, size_t n, double* cost, std::vector<double>* c) {
    std::unique_lock<std::mutex> lock(mutex_);
    Slot& s = slots_[i];
    s.x.assign(x, x + n);
    s.pending = true;
    s.ready = false;
    changed_.notify_all();
    changed_.wait(lock, [&] { return s.ready; });
    if (s.stopped) return false;
    *cost = s.cost;
    *c = s.c;
    return true;
  }

  // Whether slot i takes another search, and from where: asked with the other searches waiting
  // (none is pending until this one is), so the recorder holds still.
  bool refill(const LockstepRefill& next, size_t i, int count, std::vector<double>* start,
              int* max_evals) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (slots_[i].stopped || failure_) return false;
    return next(i, count, start, max_evals);
  }

  void finished(size_t i) {
    std::lock_guard<std::mutex> lock(mutex_);
    slots_[i].done = true;
    changed_.notify_all();
  }

  // Evaluates the waiting points batch by batch until every search has finished.
  void coordinate(EvaluationRecorder& rec) {
    std::vector<double> costs, cons;
    for (;;) {
      std::vector<size_t> waiting;
      std::vector<std::vector<double>> xs;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        changed_.wait(lock, [&] {
          return std::all_of(slots_.begin(), slots_.end(),
                             [](const Slot& s) { return s.done || s.pending; });
        });
        for (size_t i = 0; i < slots_.size(); ++i)
          if (slots_[i].pending) waiting.push_back(i), xs.push_back(slots_[i].x);
      }
      if (waiting.empty()) break;
      size_t got = 0;
      if (!failure_) {
        try {
          got = rec.evaluate_batch(xs, &costs, &cons);
        } catch (...) {
          failure_ = std::current_exception();  // the searches stop; it is rethrown after
        }
      }
      std::lock_guard<std::mutex> lock(mutex_);
      for (size_t j = 0; j < waiting.size(); ++j) {
        Slot& s = slots_[waiting[j]];
        s.pending = false;
        s.ready = true;
        s.stopped = j >= got;
        if (s.stopped) continue;
        s.cost = costs[j];
        s.c.assign(cons.begin() + static_cast<long>(j * m_),
                   cons.begin() + static_cast<long>((j + 1) * m_));
      }
      changed_.notify_all();
    }
    if (failure_) std::rethrow_exception(failure_);
  }

 private:
  std::exception_ptr failure_;
  struct Slot {
    std::vector<double> x, c;
    double cost = 0.0;
    bool pending = false, ready = false, done = false, stopped = false;
  };
  std::vector<Slot> slots_;
  size_t m_;
  std::mutex mutex_;
  std::condition_variable changed_;
};

// One search's view: its point's values, the constraints of the last point kept for NLopt's
// constraint call at the same point.
struct Search {
  Lockstep* lockstep;
  size_t index;
  TuningProblem* problem;
  std::vector<double> at, c;
  double cost = 0.0;
  bool have = false;

  void values(unsigned n, const double* x) {
    if (have && std::equal(x, x + n, at.begin())) return;
    if (!lockstep->evaluate(index, x, n, &cost, &c)) throw nlopt::forced_stop();
    at.assign(x, x + n);
    have = true;
  }
};

double search_objective(unsigned n, const double* x, double* /*gradient*/, void* data) {
  auto* s = static_cast<Search*>(data);
  s->values(n, x);
  return s->cost;
}

void search_constraints(unsigned m, double* result, unsigned n, const double* x,
                        double* /*gradient*/, void* data) {
  auto* s = static_cast<Search*>(data);
  s->values(n, x);
  const auto& specs = s->problem->constraints();
  for (unsigned i = 0; i < m; ++i)
    result[i] = (specs[i].at_most ? 1.0 : -1.0) * (s->c[i] - specs[i].bound);
}

}  // namespace

std::string nlopt_lockstep_search(const std::string& algorithm, TuningProblem& p,
                                  const OptimizerOptions& o, EvaluationRecorder& rec,
                                  const std::vector<std::vector<double>>& starts,
                                  int max_evals_each, const LockstepRefill& refill) {
  const size_t m = p.constraints().size();
  Lockstep lockstep(starts.size(), m);
  std::vector<Search> searches(starts.size());
  std::vector<std::string> ends(starts.size());
  std::vector<int> refills(starts.size(), 0);
  std::vector<std::thread> threads;
  for (size_t i = 0; i < starts.size(); ++i) {
    searches[i] = {&lockstep, i, &p, {}, {}, 0.0, false};
    threads.emplace_back([&, i] {
      std::vector<double> x = starts[i];
      int max_evals = max_evals_each;
      for (;;) {
        try {
          nlopt::opt opt = nlopt_configured(algorithm, p, o, max_evals);
          opt.set_min_objective(search_objective, &searches[i]);
          if (m > 0)
            opt.add_inequality_mconstraint(search_constraints, &searches[i],
                                           std::vector<double>(m, 1e-8));
          double f = 0.0;
          ends[i] = nlopt_result_to_string(static_cast<nlopt_result>(opt.optimize(x, f)));
        } catch (const nlopt::forced_stop&) {
          ends[i] = "NLOPT_FORCED_STOP";
        } catch (const nlopt::roundoff_limited&) {
          ends[i] = "NLOPT_ROUNDOFF_LIMITED";
        } catch (const std::exception& e) {
          ends[i] = std::string("NLOPT_FAILURE: ") + e.what();
        }
        if (!lockstep.refill(refill, i, refills[i] + 1, &x, &max_evals)) break;
        ++refills[i];
      }
      lockstep.finished(i);
    });
  }
  std::exception_ptr failure;
  try {
    lockstep.coordinate(rec);
  } catch (...) {
    failure = std::current_exception();
  }
  for (std::thread& t : threads) t.join();
  if (failure) std::rethrow_exception(failure);
  int more = 0;
  for (int r : refills) more += r;
  return std::to_string(starts.size()) + " searches at once" +
         (more > 0 ? " and " + std::to_string(more) + " more in their slots" : std::string()) +
         ", the first " + ends.front();
}

}  // namespace quadtune
