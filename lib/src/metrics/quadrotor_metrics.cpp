#include "quadtune/metrics/quadrotor_metrics.hpp"

#include <cmath>

#include "quadtune/model/kinematics.hpp"

namespace quadtune {

QuadrotorMetricsAccumulator::QuadrotorMetricsAccumulator(const Scenario& scenario,
                                                         double hover_input,
                                                         double hover_speed_rad_s, double max_input,
                                                         bool inputs_are_voltages)
    : scenario_(scenario),
      hover_voltage_(hover_input),
      hover_speed_(hover_speed_rad_s),
      max_voltage_(max_input) {
  m_.inputs_are_voltages = inputs_are_voltages;
  const QuadReference& ref = scenario.reference;
  if (ref.attitude_mode) m_.axis_tracked = {false, false, true};
  const Signal* signals[4] = {&ref.x, &ref.y, &ref.z, &ref.psi};
  const char* names[4] = {"x", "y", "z", "psi"};
  for (int a = 0; a < 4; ++a) {
    if (a < 3 && !m_.axis_tracked[a]) continue;
    std::vector<StepEvent> events = signals[a]->steps(scenario.duration_s);
    for (size_t k = 0; k < events.size(); ++k) {
      StepMetrics s;
      s.axis = names[a];
      s.time_s = events[k].time_s;
      s.from = events[k].from;
      s.to = events[k].to;
      s.segment_end_s = k + 1 < events.size() ? events[k + 1].time_s : scenario.duration_s;
      m_.steps.push_back(s);
      axis_steps_[a].push_back(m_.steps.size() - 1);
    }
  }
}

void QuadrotorMetricsAccumulator::add(double t, const QuadState<double>& x,
                                      const QuadInput<double>& u, bool allocation_limited,
                                      double dt) {
  const QuadReference& ref = scenario_.reference;
  const double e[3] = {x[idx::x] - ref.x.value(t), x[idx::y] - ref.y.value(t),
                       x[idx::z] - ref.z.value(t)};
  double sq = 0.0;
  for (int a = 0; a < 3; ++a) {
    if (!m_.axis_tracked[a]) continue;
    m_.axis[a].add(t, e[a], dt);
    sq += e[a] * e[a];
  }
  last_position_error_ = std::sqrt(sq);
  m_.position.add(t, last_position_error_, dt);
  m_.final_position_error_m = last_position_error_;
  m_.yaw.add(t, wrap_angle(x[idx::psi] - ref.psi.value(t)), dt);
  // Only the step whose segment contains t can take the sample; steps of an axis are in order.
  for (int a = 0; a < 4; ++a) {
    size_t& k = cursor_[a];
    const std::vector<size_t>& list = axis_steps_[a];
    while (k < list.size() && t >= m_.steps[list[k]].segment_end_s) ++k;
    if (k < list.size()) m_.steps[list[k]].add(t, x[a == 3 ? idx::psi : idx::x + a], dt);
  }
  bool saturated = false;
  for (int i = 0; i < 4; ++i) {
    const double dv = u[i] - hover_voltage_, dw = x[idx::w1 + i] - hover_speed_;
    m_.effort_voltage += dv * dv * dt;
    m_.effort_speed += dw * dw * dt;
    saturated = saturated || u[i] <= 0.0 || u[i] >= max_voltage_;
  }
  if (saturated) m_.saturated_time_s += dt;
  if (allocation_limited) m_.allocation_limited_time_s += dt;
  // Tilt of the thrust axis from vertical is acos(cφ cθ): track the smallest cosine, take acos
  // when the metrics are read.
  // tilt <= |φ| + |θ|, so the cosines are only needed when that bound beats the record.
  const double bound = std::abs(x[idx::phi]) + std::abs(x[idx::theta]);
  if (bound > max_tilt_bound_) {
    const double c = std::cos(x[idx::phi]) * std::cos(x[idx::theta]);
    if (c < min_cos_tilt_) {
      min_cos_tilt_ = c;
      max_tilt_bound_ = std::acos(std::clamp(c, -1.0, 1.0));
    }
  }
  m_.duration_s += dt;
}

const QuadrotorMetrics& QuadrotorMetricsAccumulator::metrics() {
  m_.max_tilt_rad = std::acos(std::clamp(min_cos_tilt_, -1.0, 1.0));
  return m_;
}

}  // namespace quadtune
