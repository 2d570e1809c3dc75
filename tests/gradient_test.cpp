// DESIGN principle 1: the closed loop written once for any scalar gives exact gradients of a
// mission cost with respect to the PID gains. Oracle: central finite differences of the same
// cost computed in double.
#include <catch2/catch.hpp>

#include <cmath>
#include "gentle_scenario.hpp"

#include "quadtune/autodiff.hpp"
#include "quadtune/control/laws/cascade_pid.hpp"
#include "quadtune/sim/closed_loop.hpp"

using namespace quadtune;
using quadtune::testing::gentle;

namespace {

// ISE of the position error over the mission, for gains g (any scalar).
template <typename T>
T position_ise(const std::array<T, 18>& g, const Scenario& s) {
  const VehicleParams v = thesis_vehicle();
  const QuadrotorPlant plant = make_plant(v, s);
  CascadePidT<T> pid(v, s.reference, g);
  QuadState<T> x = initial_state(plant, s).cast<T>();
  pid.reset(0.0, x);
  T ise(0.0);
  bool limited = false;
  auto observe = [&](double t, const QuadState<T>& st, const QuadInput<T>& u, double dt) {
    const T ex = st[idx::x] - T(s.reference.x.value(t)),
            ey = st[idx::y] - T(s.reference.y.value(t));
    const T ez = st[idx::z] - T(s.reference.z.value(t));
    ise += (ex * ex + ey * ey + ez * ez) * dt;
    limited = limited || pid.allocation_limited();
    for (int i = 0; i < 4; ++i)  // a voltage clamped to [0, Vmax] is at a bound
      limited = limited || !(value_of(u[i]) > 0.0 && value_of(u[i]) < v.motor.max_voltage);
    return FailureKind::kNone;
  };
  SimulationOptions o;
  const RunStatus status = run_closed_loop(plant, pid, x, s.duration_s, o, observe);
  INFO("failure " << static_cast<int>(status.failure) << " at " << status.failure_time_s);
  REQUIRE_FALSE(status.failed);
  CHECK_FALSE(limited);  // the premise of the finite-difference oracle
  return ise;
}

}  // namespace

TEST_CASE("Jet gradients of a mission cost equal central differences", "[autodiff][pid]") {
  const Scenario s = gentle();
  const NamedGains defaults = CascadePid::default_gains();
  std::array<double, 18> g{};
  using Jet = GradientJet<CascadePidT>;
  std::array<Jet, 18> gj{};
  for (int k = 0; k < 18; ++k) {
    g[k] = defaults.specs()[k].value;
    gj[k] = Jet(g[k], k);
  }
  const Jet cost = position_ise(gj, s);
  CHECK(cost.a == Approx(position_ise(g, s)).epsilon(1e-12));  // the Jet run is the double run
  double worst = 0.0;
  int nonzero = 0;
  for (int k = 0; k < 18; ++k) {
    const double h = 1e-5 * std::max(1.0, std::abs(g[k]));
    std::array<double, 18> gp = g, gm = g;
    gp[k] += h;
    gm[k] -= h;
    const double fd = (position_ise(gp, s) - position_ise(gm, s)) / (2.0 * h);
    INFO(defaults.specs()[k].name << ": jet " << cost.v[k] << ", central difference " << fd);
    const double rel = std::abs(cost.v[k] - fd) / std::max(std::abs(fd), 1e-6);
    CHECK(rel < 1e-4);
    worst = std::max(worst, rel);
    if (std::abs(fd) > 1e-9) ++nonzero;
  }
  INFO("worst relative difference " << worst);
  CHECK(nonzero >= 16);  // the gradient is informative, not trivially zero
}
