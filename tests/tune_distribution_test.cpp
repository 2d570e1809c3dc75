// The tuning's flights spread over processes give the one-process results bit for
// bit. Two "ranks" here are two threads joined by an in-process FlightExchange, so the packing,
// the assignment of flights and the margin analyses by plant are checked in every build, the
// sanitizer build included; tests/../scripts/test-mpi checks the same over real MPI ranks.
#include <catch2/catch.hpp>

#include <condition_variable>
#include <mutex>
#include <thread>

#include "gentle_scenario.hpp"
#include "quadtune/io/sim_report.hpp"
#include "quadtune/tune/gain_problem.hpp"

using namespace quadtune;

namespace {

// Rank 0 and rank 1 of a two-process job, meeting in a mailbox.
struct Mailbox {
  std::mutex m;
  std::condition_variable cv;
  std::vector<double> job, part;
  long jobs = 0, parts = 0;
};

class ThreadExchange : public FlightExchange {
 public:
  ThreadExchange(Mailbox& box, int rank) : box_(box), rank_(rank) {}
  int rank() const override { return rank_; }
  int size() const override { return 2; }
  void broadcast(std::vector<double>& job) override {
    std::unique_lock<std::mutex> lock(box_.m);
    if (rank_ == 0) {
      box_.job = job;
      ++box_.jobs;
      box_.cv.notify_all();
    } else {
      box_.cv.wait(lock, [&] { return box_.jobs > seen_; });
      job = box_.job;
      ++seen_;
    }
  }
  std::vector<std::vector<double>> gather(const std::vector<double>& part) override {
    std::unique_lock<std::mutex> lock(box_.m);
    if (rank_ == 1) {
      box_.part = part;
      ++box_.parts;
      box_.cv.notify_all();
      return {};
    }
    box_.cv.wait(lock, [&] { return box_.parts > seen_; });
    ++seen_;
    return {part, box_.part};
  }

 private:
  Mailbox& box_;
  int rank_;
  long seen_ = 0;
};

}  // namespace

TEST_CASE("Tuning flights spread over two ranks give the one-process values bit for bit",
          "[tune][mpi]") {
  GainTuningOptions o;
  o.scenarios = {{quadtune::testing::gentle(), 1.0}};
  o.free = {"x.kp", "x.kd", "U2.kp", "U3.kd", "U1.ki"};
  o.robust.samples = 4;  // 5 plants: an odd split, 3 flights to rank 0 and 2 to rank 1
  o.robust.seed = 9;
  o.residual_interval_s = 0.1;
  o.constraints = {{"max_tilt_deg", 10.0, true}, {"roll.phase_margin_deg", 30.0, false}};
  GainProblem alone(o);
  const int n = alone.dimension(), m = 2, R = alone.num_residuals();
  std::vector<double> z = alone.start();
  for (double& zj : z) zj = std::max(zj, 0.1);

  // The oracle: one process.
  std::vector<double> g1(n), c1(m), jc1(m * n), r1(R), rj1(static_cast<size_t>(R) * n);
  const double J1 = alone.cost(z.data(), g1.data());
  alone.constraint_values(z.data(), c1.data(), jc1.data());
  alone.residuals(z.data(), r1.data(), rj1.data());
  const GainEvaluation e1 = alone.evaluate(z.data());

  Mailbox box;
  ThreadExchange x0(box, 0), x1(box, 1);
  GainProblem root(o), worker(o);
  worker.distribute(&x1);
  std::thread rank1([&] { worker.serve(); });
  root.distribute(&x0);
  std::vector<double> g2(n), c2(m), jc2(m * n), r2(R), rj2(static_cast<size_t>(R) * n);
  const double J2 = root.cost(z.data(), g2.data());
  root.constraint_values(z.data(), c2.data(), jc2.data());
  root.residuals(z.data(), r2.data(), rj2.data());
  std::vector<double> z_other = z;
  z_other[0] = 0.5;  // a second point: the assignment now follows the flown times
  const GainEvaluation e2 = root.evaluate(z.data());
  const GainEvaluation other2 = root.evaluate(z_other.data());
  root.release();
  rank1.join();

  CHECK(J2 == J1);
  CHECK(g2 == g1);
  CHECK(c2 == c1);
  CHECK(jc2 == jc1);  // the margin analyses by plant, the Jet constraint Jacobians
  CHECK(r2 == r1);
  CHECK(rj2 == rj1);
  REQUIRE(e2.cases.size() == 5);
  for (size_t k = 0; k < e1.cases.size(); ++k) {
    CHECK(e2.cases[k].plant == e1.cases[k].plant);
    CHECK(e2.cases[k].cost == e1.cases[k].cost);
    CHECK(e2.cases[k].terms.position_itae == e1.cases[k].terms.position_itae);
  }
  CHECK(other2.cost == alone.evaluate(z_other.data()).cost);
}

TEST_CASE("Validation flights spread over two ranks give the one-process validation bit for bit",
          "[tune][mpi]") {
  GainTuningOptions o;
  o.scenarios = {{quadtune::testing::gentle(), 1.0}};
  o.free = {"x.kp", "x.kd", "U2.kp", "U3.kd"};
  o.robust.samples = 2;  // 3 plants
  o.robust.seed = 4;
  Scenario steps;  // steps on x and z: step metrics travel too
  steps.name = "steps";
  steps.duration_s = 3.0;
  steps.reference.x = Signal::piecewise({0.5}, {0.0, 0.4});
  steps.reference.y = Signal::constant(0.0);
  steps.reference.z = Signal::piecewise({1.0}, {0.0, -0.2});
  steps.reference.psi = Signal::constant(0.0);
  const std::vector<Scenario> held_out = {quadtune::testing::gentle(), steps};
  GainProblem alone(o);
  std::vector<double> z = alone.start();
  z[0] *= 1.3;
  z[2] *= 0.8;
  // The oracle: every flight in this process.
  const std::vector<ScenarioValidation> one = validate_gains(
      o.base, alone.plants(), held_out, alone.start_gains(), alone.gains_at(z.data()));

  Mailbox box;
  ThreadExchange x0(box, 0), x1(box, 1);
  GainProblem root(o), worker(o);
  root.set_validation(held_out, {});
  worker.set_validation(held_out, {});
  worker.distribute(&x1);
  std::thread rank1([&] { worker.serve(); });
  root.distribute(&x0);
  const double J = root.cost(z.data(), nullptr);  // an evaluation before: the jobs interleave
  const std::vector<ScenarioValidation> two = root.validate(z.data());
  root.release();
  rank1.join();

  CHECK(J == alone.cost(z.data(), nullptr));
  REQUIRE(two.size() == one.size());
  for (size_t s = 0; s < one.size(); ++s) {
    CHECK(two[s].scenario.name == one[s].scenario.name);
    CHECK(two[s].regressed == one[s].regressed);
    REQUIRE(two[s].flights.size() == 3);
    for (size_t p = 0; p < 3; ++p) {
      const ValidationFlight &a = one[s].flights[p], &b = two[s].flights[p];
      CHECK(b.plant == a.plant);
      CHECK(b.why == a.why);
      CHECK(b.initial.status.failed == a.initial.status.failed);
      CHECK(b.best.status.failed == a.best.status.failed);
      CHECK(metrics_to_json(b.initial.metrics).dump() == metrics_to_json(a.initial.metrics).dump());
      CHECK(metrics_to_json(b.best.metrics).dump() == metrics_to_json(a.best.metrics).dump());
    }
  }
  // The tuned gains differ from the start: the two halves of each pair are different flights.
  CHECK(one[0].flights[0].best.metrics.position.itae !=
        one[0].flights[0].initial.metrics.position.itae);
}
