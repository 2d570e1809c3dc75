#include "quadtune/linear/hover_model.hpp"

#include <cmath>

#include "quadtune/autodiff.hpp"

namespace quadtune {

QuadReference hover_reference(const HoverPoint& at) {
  QuadReference ref;
  ref.x = Signal::constant(at.x);
  ref.y = Signal::constant(at.y);
  ref.z = Signal::constant(at.z);
  ref.psi = Signal::constant(at.psi);
  return ref;
}

OpenLoopModel open_loop_model(const QuadrotorPlant& plant_in, const HoverPoint& at,
                              bool ideal_rotors) {
  using J = LinearizationJet;
  QuadrotorPlant plant = plant_in;
  plant.ideal_rotors = ideal_rotors;
  OpenLoopModel out;
  out.trim = hover_trim(plant.params, plant.mass.at(0.0), at.x, at.y, at.z, at.psi);
  const int n = ideal_rotors ? 12 : kStateSize;
  QuadState<J> x;
  QuadInput<J> u;
  for (int i = 0; i < kStateSize; ++i) x[i] = J(out.trim.state[i]);
  for (int i = 0; i < n; ++i) x[i].v[i] = 1.0;
  for (int i = 0; i < kInputSize; ++i) {
    u[i] = J(ideal_rotors ? out.trim.rotor_speed_rad_s : out.trim.voltage);
    u[i].v[n + i] = 1.0;
  }
  if (ideal_rotors)
    for (int i = 0; i < 4; ++i) x[idx::w1 + i] = u[i];  // ω follows its command
  const QuadState<J> dx = plant.derivative(0.0, x, u);
  StateSpace& s = out.sys;
  s.A.resize(n, n);
  s.B.resize(n, kInputSize);
  for (int r = 0; r < n; ++r) {
    out.equilibrium_residual = std::max(out.equilibrium_residual, std::abs(dx[r].a));
    for (int c = 0; c < n; ++c) s.A(r, c) = dx[r].v[c];
    for (int c = 0; c < kInputSize; ++c) s.B(r, c) = dx[r].v[n + c];
  }
  s.C = Eigen::MatrixXd::Identity(n, n);
  s.D = Eigen::MatrixXd::Zero(n, kInputSize);
  for (int i = 0; i < n; ++i) s.state_names.emplace_back(kStateNames[i]);
  static const char* const kSpeedCommands[] = {"w1_cmd", "w2_cmd", "w3_cmd", "w4_cmd"};
  for (int i = 0; i < kInputSize; ++i)
    s.input_names.emplace_back(ideal_rotors ? std::string_view(kSpeedCommands[i]) : kInputNames[i]);
  s.output_names = s.state_names;
  return out;
}

}  // namespace quadtune
