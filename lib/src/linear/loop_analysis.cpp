#include "quadtune/linear/loop_analysis.hpp"

#include <cassert>

#include <algorithm>

#include "quadtune/linear/sampled_closed_loop.hpp"

namespace quadtune {

LoopAnalysis analyze_pid(const VehicleParams& nominal, const QuadrotorPlant& plant,
                         const NamedGains& gains, const CascadePidOptions& options,
                         const HoverPoint& at, const AnalysisOptions& o) {
  LoopAnalysis a;
  if (o.open_loop_models) {
    a.open_loop = open_loop_model(plant, at, false);
    a.open_loop_ideal = open_loop_model(plant, at, true);
  }
  a.closed_loop = pid_closed_loop(nominal, plant, gains, options, at, {});
  const Eigen::VectorXcd ev =
      Eigen::EigenSolver<Eigen::MatrixXd>(a.closed_loop.sys.A, false).eigenvalues();
  a.eigenvalues.assign(ev.data(), ev.data() + ev.size());
  std::sort(a.eigenvalues.begin(), a.eigenvalues.end(),
            [](std::complex<double> p, std::complex<double> q) {
              return p.real() != q.real() ? p.real() > q.real() : p.imag() > q.imag();
            });
  a.stable = std::all_of(a.eigenvalues.begin(), a.eigenvalues.end(),
                         [](std::complex<double> l) { return l.real() < 0.0; });
  for (LoopPoint p : kAllLoopPoints) {
    BrokenLoop b;
    b.point = p;
    b.loop_transfer = loop_transfer(pid_closed_loop(nominal, plant, gains, options, at, {p}));
    b.margins = loop_margins(b.loop_transfer, o.margins);
    a.loops.push_back(std::move(b));
  }
  if (o.multiloop) {
    const ClosedLoopModel all =
        pid_closed_loop(nominal, plant, gains, options, at,
                        {LoopPoint::kU1, LoopPoint::kU2, LoopPoint::kU3, LoopPoint::kU4});
    a.multiloop = multiloop_disk_margin(loop_transfer(all), o.margins);
  }
  return a;
}

namespace {

template <typename Controller>
LoopAnalysis analyze_sampled(const QuadrotorPlant& plant, const Controller& c0,
                             const HoverTrim& trim, double T, const HoverPoint& at,
                             const AnalysisOptions& o) {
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
  std::sort(a.eigenvalues.begin(), a.eigenvalues.end(),
            [](std::complex<double> p, std::complex<double> q) {
              return p.real() != q.real() ? p.real() > q.real() : p.imag() > q.imag();
            });
  for (LoopPoint p : kAllLoopPoints) {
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
  if (law.linearization == Linearization::kContinuousJet) {
    return analyze_pid(m.vehicle, plant, gains, pid_options(m.controller), at, o);
  }
  NamedGains frozen = gains;  // estimates frozen at their values: no adaptation
  for (std::string_view g : law.adaptation_gains) frozen.set(g, 0.0);
  return with_quadrotor_law(m.controller, m.vehicle, ref, frozen, [&](auto& c) -> LoopAnalysis {
    // The sampled-data path needs the law's loop states (command filters, compensators).
    if constexpr (requires { c.loop_state(); }) {
      c.reset(0.0, trim.state);
      c.update(0.0, trim.state, T);
      return analyze_sampled(plant, c, trim, T, at, o);
    } else {
      assert(false && "a law without loop states is linearized by Jet (kContinuousJet)");
      return {};
    }
  });
}

}  // namespace quadtune
