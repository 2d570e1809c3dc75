// A flight's status and metrics packed as doubles and read back (what a rank sends rank 0 for a
// validation flight) are the same bits: the report written from them is the same text.
#include <catch2/catch.hpp>

#include "quadtune/io/sim_report.hpp"
#include "quadtune/sim/run_packing.hpp"

using namespace quadtune;

namespace {

// A 4 s mission with steps on x, z and yaw, so that step metrics travel too.
Mission stepping_mission() {
  Mission m;
  m.scenario.name = "steps";
  m.scenario.duration_s = 4.0;
  m.scenario.reference.x = Signal::piecewise({1.0}, {0.0, 0.5});
  m.scenario.reference.y = Signal::constant(0.0);
  m.scenario.reference.z = Signal::piecewise({2.0}, {0.0, -0.3});
  m.scenario.reference.psi = Signal::piecewise({0.5}, {0.0, 0.2});
  return m;
}

}  // namespace

TEST_CASE("A packed run reads back to the same status and metrics", "[sim][mpi]") {
  const QuadrotorRun run = run_mission(stepping_mission());
  REQUIRE(run.metrics.steps.size() >= 3);
  std::vector<double> packed;
  pack_run(run, packed);
  pack_run(run, packed);  // two in a row: the cursor lands on the second
  QuadrotorRun a, b;
  const double* next = unpack_run(packed.data(), packed.data() + packed.size(), &a);
  CHECK(unpack_run(next, packed.data() + packed.size(), &b) == packed.data() + packed.size());
  for (const QuadrotorRun* back : {&a, &b}) {
    CHECK(back->status.failed == run.status.failed);
    CHECK(back->status.failure == run.status.failure);
    CHECK(back->status.steps == run.status.steps);
    CHECK(metrics_to_json(back->metrics).dump() == metrics_to_json(run.metrics).dump());
    REQUIRE(back->metrics.steps.size() == run.metrics.steps.size());
    for (size_t i = 0; i < run.metrics.steps.size(); ++i) {
      CHECK(back->metrics.steps[i].axis == run.metrics.steps[i].axis);
      CHECK(back->metrics.steps[i].rise_time_s() == run.metrics.steps[i].rise_time_s());
      CHECK(back->metrics.steps[i].settling_time_s() == run.metrics.steps[i].settling_time_s());
    }
  }

  // A failed flight keeps its failure.
  Mission wild = stepping_mission();
  wild.gains = {{"U2.kp", 400.0}, {"U2.kd", 0.0}};
  const QuadrotorRun failed = run_mission(wild);
  REQUIRE(failed.status.failed);
  std::vector<double> f;
  pack_run(failed, f);
  QuadrotorRun back;
  unpack_run(f.data(), f.data() + f.size(), &back);
  CHECK(back.status.failed);
  CHECK(back.status.failure == failed.status.failure);
  CHECK(back.status.failure_time_s == failed.status.failure_time_s);

  // A short or corrupted list is refused, never read past its end.
  QuadrotorRun sink;
  CHECK_THROWS(unpack_run(packed.data(), packed.data() + 10, &sink));
  std::vector<double> bad = packed;
  bad[0] = 0.5;  // "failed" is a flag
  CHECK_THROWS(unpack_run(bad.data(), bad.data() + bad.size(), &sink));
}
