#include "quadtune/sim/run_packing.hpp"

#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

namespace quadtune {
namespace {

const std::array<const char*, 4> kStepAxes = {"x", "y", "z", "psi"};

void put(std::vector<double>& out, const ErrorIntegrals& e) {
  out.insert(out.end(), {e.ise, e.iae, e.itae, e.max_abs, e.duration_s});
}

// Reads from a cursor that checks every read against the end of the list.
class Reader {
 public:
  Reader(const double* p, const double* end) : p_(p), end_(end) {}
  double number() {
    if (p_ >= end_) throw std::runtime_error("run packing: short list");
    return *p_++;
  }
  bool flag() {
    const double v = number();
    if (v != 0.0 && v != 1.0) throw std::runtime_error("run packing: a flag not 0 or 1");
    return v == 1.0;
  }
  size_t count(size_t at_most) {
    const double v = number();
    if (!(v >= 0.0 && v <= static_cast<double>(at_most) && v == std::floor(v)))
      throw std::runtime_error("run packing: a bad count");
    return static_cast<size_t>(v);
  }
  void integrals(ErrorIntegrals& e) {
    e.ise = number();
    e.iae = number();
    e.itae = number();
    e.max_abs = number();
    e.duration_s = number();
  }
  const double* at() const { return p_; }
  size_t left() const { return static_cast<size_t>(end_ - p_); }

 private:
  const double *p_, *end_;
};

constexpr size_t kStepDoubles = 15;  // the values of one step

}  // namespace

void pack_run(const QuadrotorRun& run, std::vector<double>& out) {
  const RunStatus& s = run.status;
  out.insert(out.end(), {s.failed ? 1.0 : 0.0, static_cast<double>(static_cast<int>(s.failure)),
                         s.failure_time_s, static_cast<double>(s.steps)});
  const QuadrotorMetrics& m = run.metrics;
  for (bool t : m.axis_tracked) out.push_back(t ? 1.0 : 0.0);
  for (const ErrorIntegrals& e : m.axis) put(out, e);
  put(out, m.position);
  put(out, m.yaw);
  out.insert(out.end(), {m.final_position_error_m, m.inputs_are_voltages ? 1.0 : 0.0,
                         m.effort_voltage, m.effort_speed, m.saturated_time_s,
                         m.allocation_limited_time_s, m.max_tilt_rad, m.duration_s});
  out.push_back(static_cast<double>(m.steps.size()));
  for (const StepMetrics& st : m.steps) {
    size_t axis = 0;
    while (axis < kStepAxes.size() && st.axis != kStepAxes[axis]) ++axis;
    if (axis == kStepAxes.size())
      throw std::runtime_error("run packing: a step on axis \"" + st.axis + "\"");
    out.insert(out.end(), {static_cast<double>(axis), st.time_s, st.from, st.to, st.segment_end_s,
                           st.overshoot_pct, st.steady_state_error, st.t10_, st.t90_,
                           st.last_outside_, st.started_ ? 1.0 : 0.0,
                           st.outside_at_end_ ? 1.0 : 0.0, st.height_, st.band_, st.extreme_});
  }
}

const double* unpack_run(const double* p, const double* end, QuadrotorRun* run) {
  Reader r(p, end);
  *run = QuadrotorRun{};
  RunStatus& s = run->status;
  s.failed = r.flag();
  s.failure = static_cast<FailureKind>(r.count(static_cast<size_t>(FailureKind::kPositionError)));
  s.failure_time_s = r.number();
  s.steps = static_cast<long>(r.number());
  QuadrotorMetrics& m = run->metrics;
  for (bool& t : m.axis_tracked) t = r.flag();
  for (ErrorIntegrals& e : m.axis) r.integrals(e);
  r.integrals(m.position);
  r.integrals(m.yaw);
  m.final_position_error_m = r.number();
  m.inputs_are_voltages = r.flag();
  m.effort_voltage = r.number();
  m.effort_speed = r.number();
  m.saturated_time_s = r.number();
  m.allocation_limited_time_s = r.number();
  m.max_tilt_rad = r.number();
  m.duration_s = r.number();
  // The count cannot ask for more steps than the list holds.
  const size_t steps = r.count(r.left() / kStepDoubles);
  m.steps.resize(steps);
  for (StepMetrics& st : m.steps) {
    st.axis = kStepAxes[r.count(kStepAxes.size() - 1)];
    st.time_s = r.number();
    st.from = r.number();
    st.to = r.number();
    st.segment_end_s = r.number();
    st.overshoot_pct = r.number();
    st.steady_state_error = r.number();
    st.t10_ = r.number();
    st.t90_ = r.number();
    st.last_outside_ = r.number();
    st.started_ = r.flag();
    st.outside_at_end_ = r.flag();
    st.height_ = r.number();
    st.band_ = r.number();
    st.extreme_ = r.number();
  }
  return r.at();
}

}  // namespace quadtune
