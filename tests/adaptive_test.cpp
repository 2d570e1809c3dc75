// The thesis's adaptive examples against their known answers (SPEC §4.4, §4.5) and the adaptive
// backstepping scenarios (SPEC §4.3, §5) against the non-adaptive laws with the same model.
#include <catch2/catch.hpp>
#include <cmath>

#include "quadtune/sim/mission.hpp"

using namespace quadtune;

namespace {

TrackingRun run_example(const std::string& scenario,
                        std::vector<std::pair<std::string, double>> gains = {}) {
  Mission m;
  m.controller.kind = ControllerKind::kAdaptive;
  m.scenario = *builtin_scenario(scenario);
  m.gains = std::move(gains);
  return run_tracking_mission(m);
}

double estimate(const std::vector<Estimate>& e, const std::string& name, bool truth = false) {
  for (const Estimate& x : e)
    if (x.name == name) return truth ? x.true_value : x.final_value;
  FAIL("no estimate " << name);
  return 0.0;
}

// RMS of (psi − psi_ref) over t >= t0 from a trajectory logged every step.
double yaw_rms_after(const Trajectory& tr, double t0) {
  size_t psi = 0, ref = 0;
  for (size_t c = 0; c < tr.columns().size(); ++c) {
    if (tr.columns()[c] == "psi") psi = c;
    if (tr.columns()[c] == "psi_ref") ref = c;
  }
  double sum = 0.0;
  int n = 0;
  for (size_t r = 0; r < tr.rows(); ++r) {
    if (tr.at(r, 0) < t0) continue;
    const double e = tr.at(r, psi) - tr.at(r, ref);
    sum += e * e;
    ++n;
  }
  return std::sqrt(sum / n);
}

QuadrotorRun fly(ControllerKind k, const std::string& scenario,
                 std::vector<std::pair<std::string, double>> gains = {}, int log_every = 0) {
  Mission m;
  m.controller.kind = k;
  m.scenario = *builtin_scenario(scenario);
  m.gains = std::move(gains);
  m.simulation.log_every_steps = log_every;
  return run_mission(m);
}

}  // namespace

TEST_CASE("MRAC with a sine reference converges to the ideal gains 4/3 and -5/3",
          "[adaptive][mrac]") {
  // SPEC §4.4 (Slotine & Li, Applied Nonlinear Control, example 8.1): r = 4 sin 3t is
  // persistently exciting, so k̂r → bm/b = 4/3 and k̂y → −(am + a)/b = −5/3 by 20 s.
  const TrackingRun run = run_example("mrac-sine");
  REQUIRE_FALSE(run.status.failed);
  CHECK(estimate(run.estimates, "k_r") == Approx(4.0 / 3.0).epsilon(0.01));
  CHECK(estimate(run.estimates, "k_y") == Approx(-5.0 / 3.0).epsilon(0.01));
  CHECK(estimate(run.estimates, "k_r", true) == Approx(4.0 / 3.0).epsilon(1e-15));
  CHECK(std::abs(run.metrics.final_error) < 1e-3);  // e = y − ym → 0
}

TEST_CASE("MRAC with a constant reference tracks without identifying the gains",
          "[adaptive][mrac]") {
  // r = 4 is not exciting: e → 0 but (k̂r, k̂y) stop on the line that makes y = ym = r an
  // equilibrium of ẏ = y + 3u: 4 k̂r + 4 k̂y = u = −4/3, i.e. k̂r + k̂y = −1/3.
  const TrackingRun run = run_example("mrac-constant");
  REQUIRE_FALSE(run.status.failed);
  CHECK(std::abs(run.metrics.final_error) < 1e-3);
  const double kr = estimate(run.estimates, "k_r"), ky = estimate(run.estimates, "k_y");
  CHECK(kr + ky == Approx(-1.0 / 3.0).margin(1e-4));
  CHECK(std::abs(kr - 4.0 / 3.0) > 0.1);  // not the ideal value (Slotine & Li fig. 8.2)
}

TEST_CASE("Adaptive sliding-mode rotor control tracks and learns the motor", "[adaptive][asmc]") {
  const TrackingRun smooth = run_example("rotor-asmc");
  const TrackingRun sign = run_example("rotor-asmc", {{"boundary_layer", 0.0}});
  REQUIRE_FALSE(smooth.status.failed);
  REQUIRE_FALSE(sign.status.failed);
  // Tracking of ωd = 200 + 50 sin 2t: RMS error 1.13 rad/s measured (0.5 % of ωd).
  CHECK(smooth.metrics.error.rms() < 2.0);
  CHECK(std::abs(smooth.metrics.final_error) < 1.0);
  // sign(s) chatters: the voltage's total variation is 37x that of the 2 rad/s boundary layer
  // (2099 V against 57 V measured).
  CHECK(sign.metrics.control_total_variation > 10.0 * smooth.metrics.control_total_variation);
  // Estimates start at half the table values. h = 1/b is identified to within 10 %; a0, a1, a2
  // are nearly collinear over 150..250 rad/s, so check what is identifiable: the holding
  // voltage a0 + a1 ω + a2 ω², whose worst error over that range falls below 15 % of its start.
  CHECK(estimate(smooth.estimates, "h") ==
        Approx(estimate(smooth.estimates, "h", true)).epsilon(0.1));
  auto holding = [&](bool truth, double w) {
    return estimate(smooth.estimates, "a0", truth) + estimate(smooth.estimates, "a1", truth) * w +
           estimate(smooth.estimates, "a2", truth) * w * w;
  };
  double worst = 0.0, worst0 = 0.0;
  for (double w = 150.0; w <= 250.0; w += 1.0) {
    worst = std::max(worst, std::abs(holding(false, w) - holding(true, w)));
    worst0 = std::max(worst0, std::abs(0.5 * holding(true, w) - holding(true, w)));
  }
  CHECK(worst < 0.15 * worst0);
}

TEST_CASE("Adaptive backstepping learns the mass on adaptive-altitude",
          "[adaptive][backstepping]") {
  // Plant mass 0.60 → 0.50 kg over 50 s, Kfdz 10x; the controller starts at m̂ = 0.486.
  const QuadrotorRun adaptive = fly(ControllerKind::kAdaptive, "adaptive-altitude");
  const QuadrotorRun fixed = fly(ControllerKind::kBackstepping, "adaptive-altitude");
  REQUIRE_FALSE(adaptive.status.failed);
  // m̂(50 s) = 0.5012 kg measured against the true 0.500 kg.
  CHECK(estimate(adaptive.estimates, "mass") == Approx(0.50).epsilon(0.01));
  CHECK(estimate(adaptive.estimates, "mass", true) == Approx(0.50).epsilon(1e-12));
  // The 20 m step is tracked: 4 mm off at 50 s, where backstepping with the table mass is 63 mm
  // low (its steady error from the 3 % mass mismatch).
  CHECK(std::abs(adaptive.final_state[idx::z] - 20.0) < 0.02);
  CHECK(std::abs(fixed.final_state[idx::z] - 20.0) > 0.04);
  const StepMetrics* step = nullptr;
  for (const StepMetrics& s : adaptive.metrics.steps)
    if (s.axis == "z") step = &s;
  REQUIRE(step != nullptr);
  CHECK(step->settling_time_s() > 0.0);  // settled into the 2 % band within the segment
}

TEST_CASE("Adaptive backstepping tracks the yaw sine better than the same law without adaptation",
          "[adaptive][backstepping]") {
  // adaptive-yaw: plant Iy = 1.3 Ix and Kfaz 3x; every controller believes the table. Compare the
  // steady yaw error over [40, 50] s, after the last altitude step: measured 8.2e-6 rad adaptive,
  // 8.4e-5 rad for the same law with γψ = 0 (4.20 with the table values), 1.2e-3 rad for the
  // backstepping of §4.2.
  const QuadrotorRun adaptive = fly(ControllerKind::kAdaptive, "adaptive-yaw", {}, 1);
  const QuadrotorRun frozen =
      fly(ControllerKind::kAdaptive, "adaptive-yaw", {{"gamma.psi", 0.0}}, 1);
  const QuadrotorRun fixed = fly(ControllerKind::kBackstepping, "adaptive-yaw", {}, 1);
  REQUIRE_FALSE(adaptive.status.failed);
  const double e_adaptive = yaw_rms_after(adaptive.trajectory, 40.0);
  const double e_frozen = yaw_rms_after(frozen.trajectory, 40.0);
  const double e_fixed = yaw_rms_after(fixed.trajectory, 40.0);
  INFO("yaw RMS on [40, 50] s: adaptive " << e_adaptive << ", gamma 0 " << e_frozen
                                          << ", backstepping " << e_fixed);
  CHECK(e_adaptive < 0.25 * e_frozen);
  CHECK(e_adaptive < 0.05 * e_fixed);
  // The unknown yaw friction is learnt: K̂faz within 15 % of 3 x 6.354e-4.
  CHECK(estimate(adaptive.estimates, "Kfaz") == Approx(3.0 * 6.354e-4).epsilon(0.15));
  CHECK(estimate(frozen.estimates, "Kfaz") == Approx(6.354e-4).epsilon(1e-12));
}

TEST_CASE("Backstepping and the thesis PID both fly aerodrome, backstepping with lower ITAE",
          "[backstepping][pid]") {
  const QuadrotorRun pid = fly(ControllerKind::kPid, "aerodrome");
  const QuadrotorRun bs = fly(ControllerKind::kBackstepping, "aerodrome");
  REQUIRE_FALSE(pid.status.failed);
  REQUIRE_FALSE(bs.status.failed);
  // Measured position ITAE: 6150 m s² (PID, Table 3.3) against 1507 m s² (backstepping).
  CHECK(bs.metrics.position.itae < 0.5 * pid.metrics.position.itae);
  CHECK(bs.metrics.final_position_error_m < 0.05);
}

TEST_CASE("Backstepping flies helix-climb", "[backstepping]") {
  const QuadrotorRun run = fly(ControllerKind::kBackstepping, "helix-climb");
  REQUIRE_FALSE(run.status.failed);
  // Reference at 50 s: (sin 42.5, cos 42.5, 50); measured error 1 mm.
  CHECK(run.metrics.final_position_error_m < 0.01);
}
