#include "quadtune/io/linearize_report.hpp"

#include <cmath>

#include "quadtune/io/sim_report.hpp"

namespace quadtune {
namespace {

using ojson = nlohmann::ordered_json;

ojson number_or_null(double v) {
  return std::isfinite(v) ? ojson(v) : ojson(nullptr);
}

// key: value, or null with key_infinite: true.
void put_margin(ojson& o, const std::string& key, double v) {
  o[key] = number_or_null(v);
  if (std::isinf(v)) o[key + "_infinite"] = true;
}

ojson crossings(const std::vector<Crossing>& list) {
  ojson out = ojson::array();
  for (const Crossing& c : list) out.push_back({c.frequency_rad_s, c.value});
  return out;
}

ojson names(const std::vector<std::string>& v) {
  ojson out = ojson::array();
  for (const std::string& s : v) out.push_back(s);
  return out;
}

ojson model(const OpenLoopModel& m) {
  return {{"A", matrix_to_json(m.sys.A)},
          {"B", matrix_to_json(m.sys.B)},
          {"state_names", names(m.sys.state_names)},
          {"input_names", names(m.sys.input_names)},
          {"equilibrium_residual", m.equilibrium_residual}};
}

ojson disk_json(const DiskMargin& d) {
  return {{"gain_range", {d.gain_lower, number_or_null(d.gain_upper)}},
          {"phase_deg", d.phase_deg},
          {"frequency_rad_s", number_or_null(d.frequency_rad_s)}};
}

}  // namespace

ojson matrix_to_json(const Eigen::MatrixXd& m) {
  ojson rows = ojson::array();
  for (int r = 0; r < m.rows(); ++r) {
    ojson row = ojson::array();
    for (int c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    rows.push_back(row);
  }
  return rows;
}

ojson loop_to_json(const BrokenLoop& b, bool with_transfer) {
  const LoopMargins& m = b.margins;
  ojson o = {{"name", loop_name(b.point)}, {"break_at", break_point_name(b.point)}};
  put_margin(o, "gain_margin_db", m.gain_margin_db);
  o["phase_crossover_rad_s"] = number_or_null(m.phase_crossover_rad_s);
  put_margin(o, "phase_margin_deg", m.phase_margin_deg);
  o["gain_crossover_rad_s"] = number_or_null(m.gain_crossover_rad_s);
  put_margin(o, "delay_margin_s", m.delay_margin_s);
  o["disk_margin_alpha"] = m.disk.alpha;
  o["disk_gain_range"] = {m.disk.gain_lower, number_or_null(m.disk.gain_upper)};
  o["disk_phase_deg"] = m.disk.phase_deg;
  o["closed_loop_stable"] = m.closed_loop_stable;
  o["crossings"] = {{"gain_margins_db", crossings(m.gain_margins)},
                    {"phase_margins_deg", crossings(m.phase_margins)},
                    {"delay_margins_s", crossings(m.delay_margins)}};
  if (with_transfer)
    o["loop_transfer"] = {{"A", matrix_to_json(b.loop_transfer.A)},
                          {"B", matrix_to_json(b.loop_transfer.B)},
                          {"C", matrix_to_json(b.loop_transfer.C)},
                          {"D", matrix_to_json(b.loop_transfer.D)},
                          {"sample_time_s", b.loop_transfer.sample_time_s}};
  return o;
}

ojson linearize_report(const Mission& m, const NamedGains& gains, const HoverPoint& at,
                       const LoopAnalysis& a) {
  ojson state = ojson::object();
  for (int i = 0; i < kStateSize; ++i)
    state[std::string(kStateNames[i])] = a.open_loop.trim.state[i];
  const HoverTrim& t = a.open_loop.trim;
  ojson eig = ojson::array(), damping = ojson::array(), wn = ojson::array();
  for (std::complex<double> l : a.eigenvalues) {
    eig.push_back({l.real(), l.imag()});
    damping.push_back(damping_ratio(l));
    wn.push_back(std::abs(l));
  }
  ojson loops = ojson::array();
  for (const BrokenLoop& b : a.loops) loops.push_back(loop_to_json(b));
  ojson multi = {{"break_at", {"U1", "U2", "U3", "U4"}}, {"alpha_lower_bound", a.multiloop.alpha}};
  multi.update(disk_json(a.multiloop));
  return {{"schema", kLinearizeSchema},
          {"controller", controller_name(m.controller.kind)},
          {"law", law_name(m.controller.kind, ScenarioKind::kQuadrotor)},
          {"gains", gains_to_json(gains)},
          {"hover", {{"x", at.x}, {"y", at.y}, {"z", at.z}, {"psi", at.psi}}},
          {"trim",
           {{"state", state},
            {"rotor_speeds_rad_s", std::vector<double>(4, t.rotor_speed_rad_s)},
            {"voltages", std::vector<double>(4, t.voltage)}}},
          {"open_loop", model(a.open_loop)},
          {"open_loop_ideal_rotors", model(a.open_loop_ideal)},
          {"closed_loop",
           {{"state_names", names(a.closed_loop.sys.state_names)},
            {"A", matrix_to_json(a.closed_loop.sys.A)},
            {"sample_time_s", a.closed_loop.sys.sample_time_s},
            {"eigenvalues", eig},
            {"damping_ratios", damping},
            {"natural_frequencies_rad_s", wn},
            {"stable", a.stable},
            {"equilibrium_residual", a.closed_loop.equilibrium_residual}}},
          {"loops", loops},
          {"multiloop_disk_margin", multi}};
}

}  // namespace quadtune
