// Sensing and actuation between the vehicle and its law (model/sensing.hpp, sim/sensed_law.hpp).
// Oracles: the moments of a standard normal; the step response 1 − e^{−ωt} of a first-order
// low-pass; a delay's phase −ωτ and a first-order filter's −atan(ω/ωf) (textbook); the
// closed-form margins' identity L_f = F·L when one filter F sees every measured signal.
#include <catch2/catch.hpp>

#include <cmath>
#include <complex>
#include <cstdint>
#include <numbers>
#include <vector>

#include "quadtune/control/laws/cascade_pid.hpp"
#include "quadtune/control/registry.hpp"
#include "quadtune/linear/loop_analysis.hpp"
#include "quadtune/model/sensing.hpp"
#include "quadtune/model/vehicle_presets.hpp"
#include "quadtune/sim/ensemble_flight.hpp"
#include "quadtune/sim/flight.hpp"
#include "quadtune/sim/sensed_law.hpp"

using namespace quadtune;

namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

// A law that returns its tick count on every input and keeps the state it was shown.
struct ProbeLaw {
  QuadState<double> seen = QuadState<double>::Zero();
  double ticks = 0.0;
  void reset(double, const QuadState<double>&) { ticks = 0.0; }
  QuadInput<double> update(double, const QuadState<double>& x, double) {
    seen = x;
    return QuadInput<double>::Constant(ticks++);
  }
};

SensedLaw<ProbeLaw&, double> probe(ProbeLaw& law, const SensingParams& s, double T) {
  static const std::uint64_t stream = 7;
  return SensedLaw<ProbeLaw&, double>(law, s, T, std::span<const std::uint64_t>(&stream, 1));
}

// The loop transfer at `p` of the PID with `gains` on vehicle v, continuous or sampled.
StateSpace loop_at(const VehicleParams& v, const NamedGains& gains, LoopPoint p, bool sampled) {
  Mission m;
  m.vehicle = v;
  m.controller.kind = ControllerKind::kPid;
  AnalysisOptions o;
  o.sampled_data = sampled;
  o.open_loop_models = false;
  o.multiloop = false;
  const LoopAnalysis a = analyze_mission(m, QuadrotorPlant::nominal(v), gains, HoverPoint{}, o);
  return a.loops[static_cast<int>(p)].loop_transfer;
}

}  // namespace

TEST_CASE("The counter-based noise is standard normal and a function of its key and counter",
          "[sensing]") {
  // 2 × 1e5 samples: the mean's standard error is 0.0022, the variance's 0.0032 (√(2/n)); the
  // fraction within ±1 is 0.6827 (the normal's), its standard error 0.001; a pair's two
  // numbers are uncorrelated (their product's mean has standard error 0.0022).
  const std::uint64_t key = noise_key(1, 3);
  const int n = 100000;
  double sum = 0.0, sum2 = 0.0, within = 0.0, cross = 0.0;
  for (int i = 0; i < n; ++i) {
    const NormalPair z = counter_normals(key, static_cast<std::uint64_t>(i));
    for (double v : {z.first, z.second}) {
      sum += v;
      sum2 += v * v;
      within += std::abs(v) < 1.0;
    }
    cross += z.first * z.second;
  }
  const double mean = sum / (2 * n);
  CHECK(std::abs(mean) < 0.01);
  CHECK(sum2 / (2 * n) - mean * mean == Approx(1.0).margin(0.015));
  CHECK(within / (2 * n) == Approx(0.6827).margin(0.005));
  CHECK(std::abs(cross / n) < 0.01);
  CHECK(counter_normals(key, 12345).first == counter_normals(noise_key(1, 3), 12345).first);
  CHECK(counter_normals(key, 12345).first != counter_normals(noise_key(1, 4), 12345).first);
  CHECK(counter_normals(key, 12345).first != counter_normals(noise_key(2, 3), 12345).first);
}

TEST_CASE("The chain's filters, hold and delay act as their definitions say", "[sensing]") {
  const double T = 1e-3;
  ProbeLaw law;
  QuadState<double> x = QuadState<double>::Zero();
  SECTION("a first-order low-pass steps as 1 − e^{−ωt} at the ticks") {
    SensingParams s;
    s.gyro_cutoff_hz = 20.0;
    auto c = probe(law, s, T);
    c.reset(0.0, x);
    x[idx::p] = 1.0;
    const double w = 2.0 * std::numbers::pi * 20.0;
    for (int n = 1; n <= 50; ++n) {
      c.update(n * T, x, T);
      CHECK(law.seen[idx::p] == Approx(1.0 - std::exp(-w * n * T)).margin(1e-12));
    }
    CHECK(law.seen[idx::q] == 0.0);
  }
  SECTION("the D-term low-pass follows the gyro's in series") {
    SensingParams s;
    s.gyro_cutoff_hz = 20.0;
    s.dterm_cutoff_hz = 20.0;
    auto c = probe(law, s, T);
    c.reset(0.0, x);
    x[idx::q] = 1.0;
    // Two equal first-order stages: the discrete convolution of their step responses.
    const double a = 1.0 - std::exp(-2.0 * std::numbers::pi * 20.0 * T);
    double g = 0.0, d = 0.0;
    for (int n = 1; n <= 50; ++n) {
      c.update(n * T, x, T);
      g += a * (1.0 - g);
      d += a * (g - d);
      CHECK(law.seen[idx::q] == Approx(d).margin(1e-12));
    }
    CHECK(d < g);
  }
  SECTION("the estimate is held for whole periods of its rate") {
    SensingParams s;
    s.estimate_rate_hz = 100.0;  // 10 ticks of 1 ms
    auto c = probe(law, s, T);
    c.reset(0.0, x);
    for (int n = 0; n < 40; ++n) {
      x[idx::x] = n;
      x[idx::phi] = 0.01 * n;
      c.update(n * T, x, T);
      CHECK(law.seen[idx::x] == 10.0 * (n / 10));
      CHECK(law.seen[idx::phi] == 0.01 * n);  // attitude at every tick
    }
  }
  SECTION("the motor delay is whole controller periods, the first command filling it") {
    SensingParams s;
    s.motor_delay_s = 0.0049;  // rounds to 5 periods
    auto c = probe(law, s, T);
    c.reset(0.0, x);
    CHECK(c.delay_ticks() == 5);
    for (int n = 0; n < 20; ++n) CHECK(c.update(n * T, x, T)[0] == std::max(0, n - 5));
  }
  SECTION("gyro white noise has the density's per-sample deviation N/√T") {
    SensingParams s;
    s.gyro_noise_density = 0.01;  // [rad/s/√Hz]
    auto c = probe(law, s, T);
    c.reset(0.0, x);
    const int n = 20000;
    double sum2 = 0.0;
    for (int k = 0; k < n; ++k) {
      c.update(k * T, x, T);
      sum2 += law.seen[idx::r] * law.seen[idx::r];
    }
    // σ = 0.01 / √0.001 = 0.316 rad/s; the estimate's relative standard error is √(1/(2n)) = 0.5 %.
    CHECK(std::sqrt(sum2 / n) == Approx(0.01 / std::sqrt(T)).epsilon(0.03));
  }
}

TEST_CASE("A first-order filter seen by every measured signal costs atan(ωc/ωf) of phase margin",
          "[sensing][linear]") {
  // With the estimate lag 1/ωf on positions, velocities and attitude and the gyro low-pass at
  // ωf on the rates, every signal the law reads passes the same F(s) = 1/(1 + s/ωf), and the
  // rotor-speed loop (plant side) none: so L_f(s) = F(s) L(s) at each break point. Its PM is
  // 180° + ∠L(jωc) − atan(ωc/ωf), ωc the crossover of L_f (lower than L's: |F| < 1).
  const VehicleParams v = thesis_vehicle();
  const NamedGains g = CascadePid::default_gains();
  for (const double wf : {150.0, 400.0}) {
    VehicleParams vf = v;
    vf.sensing.estimate_lag_s = 1.0 / wf;
    vf.sensing.gyro_cutoff_hz = wf / (2.0 * std::numbers::pi);
    for (LoopPoint p : {LoopPoint::kU1, LoopPoint::kU2, LoopPoint::kU4}) {
      INFO("ωf " << wf << " rad/s, loop " << loop_name(p));
      const StateSpace L = loop_at(v, g, p, false), Lf = loop_at(vf, g, p, false);
      const FrequencyResponse f(L), ff(Lf);
      for (double w : {0.5, 5.0, 50.0}) {
        const std::complex<double> F = 1.0 / std::complex<double>(1.0, w / wf);
        CHECK(std::abs(ff.siso(w) - F * f.siso(w)) < 1e-9 * std::abs(f.siso(w)));
      }
      const LoopMargins m = loop_margins(Lf);
      const double wc = m.gain_crossover_rad_s;
      const double expected = 180.0 + std::arg(f.siso(wc)) * kDeg - std::atan(wc / wf) * kDeg;
      CHECK(m.phase_margin_deg == Approx(expected).margin(0.5));
      CHECK(m.phase_margin_deg < loop_margins(L).phase_margin_deg);
    }
  }
}

TEST_CASE("A motor delay τ costs ωc·τ of phase margin, continuous (Padé) and sampled (exact)",
          "[sensing][linear]") {
  // The x500's first-order rotors take the delayed command with no feedback, so the delay
  // multiplies every loop by e^{−sτ}: the crossover stays, the phase drops by ωc τ. The
  // continuous model's second-order Padé approximant has a phase error below 0.01° at
  // ωc τ < 0.3; the sampled-data model delays by whole periods, exactly.
  VehicleParams v = *vehicle_preset("x500");
  v.sensing = SensingParams{};
  const NamedGains g = cascade_pid_gains_for(CascadePid::default_gains(), v);
  VehicleParams vd = v;
  vd.sensing.motor_delay_s = 0.002;
  for (bool sampled : {false, true})
    for (LoopPoint p : {LoopPoint::kU1, LoopPoint::kU2, LoopPoint::kU3}) {
      INFO((sampled ? "sampled" : "continuous") << ", loop " << loop_name(p));
      const LoopMargins m0 = loop_margins(loop_at(v, g, p, sampled));
      const LoopMargins md = loop_margins(loop_at(vd, g, p, sampled));
      CHECK(md.gain_crossover_rad_s == Approx(m0.gain_crossover_rad_s).epsilon(1e-4));
      CHECK(md.phase_margin_deg ==
            Approx(m0.phase_margin_deg - m0.gain_crossover_rad_s * 0.002 * kDeg).margin(0.5));
    }
}

TEST_CASE("With the x500's sensing the sampled margins are the continuous ones within a tick",
          "[sensing][linear]") {
  // What the two models do not share: the sampled one has the controller's zero-order hold (a
  // lag of ωT/2) and flies each first-order filter as s ← s + α (in − s), which reads the
  // current sample and so leads 1/(1 + s/ωf) by T/2 (it is z times the hold-equivalent
  // α/(z − 1 + α)). The x500's rates pass two filters, so the models agree within
  // ωc T (1/2 + 2 · 1/2), and the shared parts (the delay exact against its Padé
  // approximant, the estimate hold as the same mean lag) add no more than 0.5°. Both take the
  // rotors' rising time constant at trim (12.5 ms; they fall in 25 ms).
  const VehicleParams v = *vehicle_preset("x500");
  const NamedGains g = cascade_pid_gains_for(CascadePid::default_gains(), v);
  const double T = SimulationOptions{}.dt_s;
  for (LoopPoint p : {LoopPoint::kU1, LoopPoint::kU2, LoopPoint::kU3, LoopPoint::kU4}) {
    INFO("loop " << loop_name(p));
    const LoopMargins c = loop_margins(loop_at(v, g, p, false));
    const LoopMargins s = loop_margins(loop_at(v, g, p, true));
    CHECK(s.gain_crossover_rad_s == Approx(c.gain_crossover_rad_s).epsilon(0.05));
    CHECK(std::abs(s.phase_margin_deg - c.phase_margin_deg) <=
          c.gain_crossover_rad_s * T * 1.5 * kDeg + 0.5);
  }
}

TEST_CASE("Noise depends on the seed and the plant's stream, and a lane flies what a plant does",
          "[sensing][ensemble]") {
  const VehicleParams v = *vehicle_preset("x500");
  Scenario s = builtin_scenario("helix").value();
  s.duration_s = 4.0;
  const NamedGains g = cascade_pid_gains_for(CascadePid::default_gains(), v);
  ControllerConfig c;
  c.kind = ControllerKind::kPid;
  std::vector<QuadrotorPlant> plants;
  for (int i = 0; i < kLaneWidth; ++i) {
    plants.push_back(QuadrotorPlant::nominal(v));
    plants.back().noise_stream = static_cast<std::uint64_t>(i % 3);  // lanes 0 and 3 alike
  }
  auto alone = [&](const QuadrotorPlant& p) {
    MissionAccumulatorT<double> acc = mission_accumulator<double>(p, s, false);
    QuadState<double> x;
    with_quadrotor_law(c, v, s.reference, g, [&](auto& law) {
      return fly(p, law, s, SimulationOptions{}, acc, x, [](double, auto&, auto&, double) {});
    });
    return acc.metrics().position.itae;
  };
  const double a0 = alone(plants[0]);
  CHECK(alone(plants[0]) == a0);  // a seed gives one flight
  CHECK(alone(plants[1]) != a0);  // another stream, another noise
  QuadrotorPlant reseeded = plants[0];
  reseeded.params.sensing.noise_seed = 2;
  CHECK(alone(reseeded) != a0);
  EnsembleFlight f = with_ensemble_law(c, v, s.reference, g, [&](auto& law) {
    return fly_ensemble(plants, law, s, SimulationOptions{});
  });
  for (int i = 0; i < kLaneWidth; ++i) {
    INFO("lane " << i);
    // Lanes take libm's sines and cosines from libmvec, within 4 ulp (ensemble_test.cpp).
    CHECK(f.acc.metrics(i).position.itae == Approx(alone(plants[i])).epsilon(1e-9));
  }
}
