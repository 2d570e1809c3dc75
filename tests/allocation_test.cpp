// DESIGN principle 4: the simulation loop allocates nothing. Oracle: a counting global operator
// new. Everything a run allocates (metrics, trajectory storage reserved up front) is allocated
// before the loop, so the number of allocations must not depend on how long the mission is.
// The references here have no steps, so the set-up (one StepMetrics per step) is the same for
// every duration.
#include <atomic>
#include <catch2/catch.hpp>
#include <cstdlib>
#include <new>

#include "quadtune/control/registry.hpp"
#include "quadtune/sim/mission.hpp"

namespace {
std::atomic<long> g_allocations{0};
}

// Every replaceable non-aligned form, so that new and delete always pair (ASan checks it).
namespace {
void* counted_malloc(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(n == 0 ? 1 : n);
}
}  // namespace

void* operator new(std::size_t n) {
  if (void* p = counted_malloc(n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  if (void* p = counted_malloc(n)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  return counted_malloc(n);
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  return counted_malloc(n);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete(void* p, const std::nothrow_t&) noexcept {
  std::free(p);
}
void operator delete[](void* p, const std::nothrow_t&) noexcept {
  std::free(p);
}

using namespace quadtune;

namespace {

long allocations_for(ControllerKind kind, const char* scenario, double duration_s, int log_every) {
  Mission m;
  m.controller.kind = kind;
  m.scenario = *builtin_scenario(scenario);
  m.scenario.duration_s = duration_s;
  m.scenario.reference.psi = Signal::sine(0.3, 0.5);  // no pulse edges
  if (m.scenario.reference.z.has_steps()) m.scenario.reference.z = Signal::constant(3.0);
  m.simulation.log_every_steps = log_every;
  bool failed = false;
  const long before = g_allocations.load();
  if (m.scenario.kind == ScenarioKind::kQuadrotor) {
    failed = run_mission(m).status.failed;
  } else {
    failed = run_tracking_mission(m).status.failed;
  }
  const long count = g_allocations.load() - before;
  CHECK_FALSE(failed);
  return count;
}

}  // namespace

TEST_CASE("A mission allocates the same whether it lasts 2 s or 40 s", "[sim][heap]") {
  // Every law of the registry: the quadrotor laws on helix and helix-climb (no steps, whose
  // step-response metrics grow with the steps a run holds), the examples on their scenarios.
  struct Case {
    ControllerKind kind;
    std::string scenario;
  };
  std::vector<Case> cases;
  for (const LawEntry& law : laws()) {
    if (law.scenarios == ScenarioKind::kQuadrotor) {
      cases.push_back({law.controller, "helix"});
      cases.push_back({law.controller, "helix-climb"});
    } else {
      cases.push_back({law.controller, std::string(law.showcase_scenario)});
    }
  }
  for (const Case& c : cases) {
    for (int log_every : {0, 10}) {
      INFO(c.scenario << ", " << controller_name(c.kind) << ", log every " << log_every);
      allocations_for(c.kind, c.scenario.c_str(), 1.0,
                      log_every);  // first-call statics (name tables)
      const long short_run = allocations_for(c.kind, c.scenario.c_str(), 2.0, log_every);
      const long long_run = allocations_for(c.kind, c.scenario.c_str(), 40.0, log_every);
      CHECK(short_run > 0);  // the counter works: set-up allocates
      CHECK(long_run == short_run);
    }
  }
}
