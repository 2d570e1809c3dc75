#include "quadtune/linear/loop_analysis.hpp"

#include <algorithm>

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

}  // namespace quadtune
