// Tuning throughput and back-end convergence, printed, never asserted.
//
//   1. Evaluations per second of J on 1 and 2 threads: one case (aerodrome, nominal), a batch of
//      candidates, a robust objective over 1 + 7 and 1 + 63 plants, and the default product's
//      point (three scenarios, J and the 13 default limits' values).
//   2. For each back end on the default problem (thesis PID, aerodrome, 18 free gains): wall
//      time and evaluations until J is within 1 % of the best J of a long reference run, and
//      where it ends.
//
//   quadtune-tune-benchmark [reference-evaluations (default 3000)]
#include <omp.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "quadtune/tune/default_tuning.hpp"
#include "quadtune/tune/gain_problem.hpp"
#include "quadtune/tune/optimizer.hpp"

using namespace quadtune;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

GainTuningOptions default_problem(int samples) {
  GainTuningOptions o;
  o.scenarios = {{builtin_scenario("aerodrome").value(), 1.0}};
  o.robust.samples = samples;
  o.robust.seed = 1;
  return o;
}

// quadtune-tune's with no arguments: its three training scenarios and its 13 limits.
GainTuningOptions default_product() {
  GainTuningOptions o;
  o.scenarios.clear();
  for (const std::string& name : default_training_scenarios())
    o.scenarios.push_back({builtin_scenario(name).value(), 1.0});
  o.constraints = default_limits();
  return o;
}

// Evaluations of J per second: `rounds` batches of `batch` distinct candidates (candidates in
// lanes), or with batch 1 one cost() at a time (the scalar kernel a sequential back end flies).
double rate(GainProblem& p, int batch, int rounds) {
  std::vector<std::vector<double>> zs(batch, p.start());
  for (int c = 0; c < batch; ++c) zs[c][0] = 0.01 * c + 0.02;  // distinct points (x.kp)
  std::vector<double> out;
  const auto t0 = std::chrono::steady_clock::now();
  for (int r = 0; r < rounds; ++r) {
    if (batch == 1) {
      static int calls = 0;  // a new point every time: the problem caches the last one
      zs[0][0] = 0.02 + 1e-4 * ++calls;
      p.cost(zs[0].data(), nullptr);
      if (!p.constraints().empty()) {
        std::vector<double> c(p.constraints().size());
        p.constraint_values(zs[0].data(), c.data(), nullptr);
      }
    } else {
      p.cost_batch(zs, &out);
    }
  }
  return batch * rounds / seconds_since(t0);
}

}  // namespace

int main(int argc, char** argv) {
  const int reference_evals = argc > 1 ? std::atoi(argv[1]) : 3000;
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // rows appear as they are measured
  const int procs = omp_get_num_procs();
  std::printf("Machine: %d hardware threads\n\n", procs);
  std::printf("1. Evaluations of J per second (50 s aerodrome mission, 1 kHz RK4)\n");
  std::printf("%-40s %12s %12s %9s\n", "objective", "1 thread", "2 threads", "speed-up");
  struct Row {
    const char* name;
    int samples, batch, rounds;
    bool product = false;  // the default product's point instead of one case
  };
  for (const Row& row : {Row{"one case, one candidate at a time", 0, 1, 24},
                         Row{"one case, batch of 8 candidates", 0, 8, 3},
                         Row{"one case, batch of 24 candidates", 0, 24, 2},
                         Row{"robust 1 + 7 plants, one candidate", 7, 1, 3},
                         Row{"robust 1 + 63 plants, one candidate", 63, 1, 1},
                         Row{"default product, one candidate + limits", 0, 1, 24, true}}) {
    GainProblem p(row.product ? default_product() : default_problem(row.samples));
    const int cases = row.product ? 3 : row.samples + 1;
    omp_set_num_threads(1);
    const double r1 = rate(p, row.batch, row.rounds);
    omp_set_num_threads(2);
    const double r2 = rate(p, row.batch, row.rounds);
    std::printf("%-40s %9.1f /s %9.1f /s %8.2fx   (%d simulations per evaluation)\n", row.name, r1,
                r2, r2 / r1, cases);
  }
  omp_set_num_threads(procs);

  std::printf("\n2. Back ends on the default problem (PID, aerodrome, 18 free gains, %d threads)\n",
              procs);
  double reference = 0.0;
  {
    GainProblem p(default_problem(0));
    OptimizerOptions o;
    std::string why;
    parse_optimizer("nlopt:GN_CRS2_LM", &o, &why);
    o.max_evaluations = reference_evals;
    o.seed = 1;
    const auto t0 = std::chrono::steady_clock::now();
    const OptimizerResult r = optimize(p, o, RunControl{});
    reference = r.best_cost;
    std::printf(
        "reference: nlopt:GN_CRS2_LM + LN_BOBYQA polish, %d evaluations, %.1f s: J %.5f "
        "(start %.5f, %.1f %% lower)\n\n",
        r.evaluations, seconds_since(t0), r.best_cost, r.start_cost,
        100.0 * (1.0 - r.best_cost / r.start_cost));
  }
  std::printf("%-20s %10s %10s %12s %10s %9s  %s\n", "back end", "final J", "vs start",
              "to 1 % of ref", "evals", "time [s]", "termination");
  for (const char* name :
       {"nlopt:LN_BOBYQA", "nlopt:LN_SBPLX", "nlopt:LN_COBYLA", "nlopt:GN_CRS2_LM",
        "nlopt:GN_ISRES", "nlopt:LD_LBFGS", "nlopt:LD_SLSQP", "ceres", "ipopt", "cmaes"}) {
    GainProblem p(default_problem(0));
    OptimizerOptions o;
    std::string why;
    parse_optimizer(name, &o, &why);
    o.max_evaluations = 400;
    o.max_time_s = 120.0;
    o.seed = 1;
    const OptimizerResult r = optimize(p, o, RunControl{});
    std::string reached = "not reached";
    for (const HistoryEntry& h : r.history)
      if (h.best_so_far <= 1.01 * reference) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%d / %.1f s", h.evaluation, h.elapsed_s);
        reached = buf;
        break;
      }
    std::printf("%-20s %10.5f %9.1f%% %12s %10d %9.1f  %s (%s)\n", name, r.best_cost,
                -100.0 * (1.0 - r.best_cost / r.start_cost), reached.c_str(), r.evaluations,
                r.elapsed_s, termination_name(r.termination), r.message.substr(0, 40).c_str());
  }
  return 0;
}
