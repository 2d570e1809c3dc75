#include "quadtune/linear/loop_analysis.hpp"

#include <algorithm>
#include <cstdint>
#include <span>
#include <type_traits>

#include "quadtune/linear/sampled_closed_loop.hpp"
#include "quadtune/sim/sensed_law.hpp"

namespace quadtune {

namespace {

// Eigenvalues sorted by real part (descending), then imaginary part.
void sort_eigenvalues(std::vector<std::complex<double>>& ev) {
  std::sort(ev.begin(), ev.end(), [](std::complex<double> p, std::complex<double> q) {
    return p.real() != q.real() ? p.real() > q.real() : p.imag() > q.imag();
  });
}

LoopAnalysis analyze_continuous(const ControllerConfig& c, const VehicleParams& nominal,
                                const QuadrotorPlant& plant, const NamedGains& gains,
                                const HoverPoint& at, const AnalysisOptions& o, double T) {
  LoopAnalysis a;
  if (o.open_loop_models) {
    a.open_loop = open_loop_model(plant, at, false);
    a.open_loop_ideal = open_loop_model(plant, at, true);
  }
  a.closed_loop = continuous_closed_loop(c, nominal, plant, gains, at, {}, T);
  const Eigen::VectorXcd ev =
      Eigen::EigenSolver<Eigen::MatrixXd>(a.closed_loop.sys.A, false).eigenvalues();
  a.eigenvalues.assign(ev.data(), ev.data() + ev.size());
  sort_eigenvalues(a.eigenvalues);
  a.stable = std::all_of(a.eigenvalues.begin(), a.eigenvalues.end(),
                         [](std::complex<double> l) { return l.real() < 0.0; });
  for (LoopPoint p : law_loop_points(c.kind)) {
    BrokenLoop b;
    b.point = p;
    b.loop_transfer = loop_transfer(continuous_closed_loop(c, nominal, plant, gains, at, {p}, T));
    b.margins = loop_margins(b.loop_transfer, o.margins);
    a.loops.push_back(std::move(b));
  }
  if (o.multiloop) {
    const ClosedLoopModel all =
        continuous_closed_loop(c, nominal, plant, gains, at,
                               {LoopPoint::kU1, LoopPoint::kU2, LoopPoint::kU3, LoopPoint::kU4}, T);
    a.multiloop = multiloop_disk_margin(loop_transfer(all), o.margins);
  }
  return a;
}

}  // namespace

LoopAnalysis analyze_pid(const VehicleParams& nominal, const QuadrotorPlant& plant,
                         const NamedGains& gains, const CascadePidOptions& options,
                         const HoverPoint& at, const AnalysisOptions& o) {
  ControllerConfig c;
  c.kind = ControllerKind::kPid;
  c.pid = options;
  c.drive = options.drive;
  return analyze_continuous(c, nominal, plant, gains, at, o, 1e-3);
}

namespace {

template <typename Controller>
LoopAnalysis analyze_sampled(const QuadrotorPlant& plant, const Controller& c0,
                             const HoverTrim& trim, double T, const HoverPoint& at,
                             const AnalysisOptions& o, const std::vector<LoopPoint>& points) {
  LoopAnalysis a;
  if (o.open_loop_models) {
    a.open_loop = open_loop_model(plant, at, false);
    a.open_loop_ideal = open_loop_model(plant, at, true);
  }
  a.closed_loop = sampled_closed_loop(plant, c0, trim, T, {});
  const Eigen::VectorXcd ev =
      Eigen::EigenSolver<Eigen::MatrixXd>(a.closed_loop.sys.A, false).eigenvalues();
  a.stable = true;
  for (int i = 0; i < ev.size(); ++i) {
    a.stable = a.stable && std::abs(ev[i]) < 1.0;
    a.eigenvalues.push_back(std::log(ev[i]) / T);  // continuous equivalent
  }
  sort_eigenvalues(a.eigenvalues);
  for (LoopPoint p : points) {
    BrokenLoop b;
    b.point = p;
    b.loop_transfer = loop_transfer(sampled_closed_loop(plant, c0, trim, T, {p}));
    b.margins = loop_margins(b.loop_transfer, o.margins);
    a.loops.push_back(std::move(b));
  }
  if (o.multiloop)
    a.multiloop = multiloop_disk_margin(
        loop_transfer(sampled_closed_loop(
            plant, c0, trim, T, {LoopPoint::kU1, LoopPoint::kU2, LoopPoint::kU3, LoopPoint::kU4})),
        o.margins);
  return a;
}

}  // namespace

LoopAnalysis analyze_mission(const Mission& m, const QuadrotorPlant& plant, const NamedGains& gains,
                             const HoverPoint& at, const AnalysisOptions& o) {
  const HoverTrim trim = hover_trim(plant.params, plant.mass.at(0.0), at.x, at.y, at.z, at.psi);
  const QuadReference ref = hover_reference(at);
  const double T = m.simulation.dt_s * m.simulation.controller_period_steps;
  const LawEntry& law = law_of(m.controller.kind, ScenarioKind::kQuadrotor);
  NamedGains frozen = gains;  // estimates frozen at their values: no adaptation
  for (std::string_view g : law.adaptation_gains) frozen.set(g, 0.0);
  if (!o.sampled_data && law.linearization == Linearization::kContinuousJet)
    return analyze_continuous(m.controller, m.vehicle, plant, frozen, at, o, T);
  // A first-order rotor rises and falls with different time constants: at trim, where the
  // command is the speed, the continuous model takes the rising branch (rotor.hpp); the sampled
  // one's central differences would straddle the kink and average the branches, so it flies a
  // plant whose rotors fall as they rise.
  QuadrotorPlant rising = plant;
  rising.params.motor.time_constant_down_s = rising.params.motor.time_constant_up_s;
  return with_quadrotor_law(m.controller, m.vehicle, ref, frozen, [&](auto& law) -> LoopAnalysis {
    // The law through the vehicle's sensing, its filters and delay among the loop states.
    const std::uint64_t stream = 0;
    SensedLaw<std::remove_reference_t<decltype(law)>, double> c(
        law, plant.params.sensing, T, std::span<const std::uint64_t>(&stream, 1));
    c.linear_model();
    c.reset(0.0, trim.state);
    c.update(0.0, trim.state, T);
    return analyze_sampled(rising, c, trim, T, at, o, law_loop_points(m.controller.kind));
  });
}

}  // namespace quadtune
