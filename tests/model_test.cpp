// Model facts of SPEC §3 and independent oracles for the dynamics of SPEC §2.
#include <catch2/catch.hpp>
#include <cmath>

#include "quadtune/autodiff.hpp"
#include "quadtune/model/allocation.hpp"
#include "quadtune/model/quadrotor.hpp"
#include "quadtune/model/trim.hpp"
#include "quadtune/sim/rk4.hpp"

using namespace quadtune;

TEST_CASE("Hover trim of the thesis vehicle matches SPEC §3", "[model]") {
  const VehicleParams v = thesis_vehicle();
  const HoverTrim trim = hover_trim(v);
  // SPEC §3: ωh = sqrt(m g / (4 Kp)) ≈ 199.85 rad/s, Vh ≈ 6.739 V.
  CHECK(trim.rotor_speed_rad_s == Approx(199.85).margin(0.005));
  CHECK(trim.voltage == Approx(6.739).margin(0.0005));
  // SPEC §3: rotor time constant at hover 1/(β1 + 2 β2 ωh) ≈ 91 ms.
  CHECK(rotor_time_constant(v.motor, trim.rotor_speed_rad_s) == Approx(0.091).margin(0.0005));
  // SPEC §2: Vmax = 12 V gives ωmax ≈ 318.8 rad/s and thrust-to-weight ≈ 2.55.
  const double w_max = max_rotor_speed(v.motor);
  CHECK(w_max == Approx(318.8).margin(0.05));
  CHECK(4.0 * v.lift_coefficient * w_max * w_max / (v.mass * kGravity) ==
        Approx(2.55).margin(0.005));
}

TEST_CASE("Hover trim stays put for 50 s open loop", "[model]") {
  // GIVEN the plant at its hover trim, WHEN held at Vh for 50 s with RK4 at 1 ms,
  // THEN it drifts less than 1e-9 m (the trim is an equilibrium of 2.37-2.40).
  const VehicleParams v = thesis_vehicle();
  const QuadrotorPlant plant = QuadrotorPlant::nominal(v);
  const HoverTrim trim = hover_trim(v, v.mass, 1.0, -2.0, 5.0, 0.3);
  QuadState<double> x = trim.state;
  const QuadInput<double> u = QuadInput<double>::Constant(trim.voltage);
  for (int k = 0; k < 50'000; ++k) x = rk4_step(plant, k * 1e-3, x, u, 1e-3);
  CHECK((x.head<3>() - trim.state.head<3>()).norm() < 1e-9);
  CHECK(std::abs(x[idx::w1] - trim.rotor_speed_rad_s) < 1e-9);
}

TEST_CASE("Free fall with linear drag follows its closed form", "[model]") {
  // Rotors at rest and V = 0: ẍ = −(Kfdx/m) ẋ, z̈ = −(Kfdz/m) ż − g. With c = K/m,
  //   x(t) = x0 + v0/c (1 − e^{−ct}),   z(t) = −g t / c + g / c² (1 − e^{−ct}) from rest.
  VehicleParams v = thesis_vehicle();
  v.Kfdx = 0.05;  // drag large enough to matter over 10 s
  v.Kfdz = 0.08;
  const QuadrotorPlant plant = QuadrotorPlant::nominal(v);
  QuadState<double> x = QuadState<double>::Zero();
  x[idx::vx] = 3.0;
  const QuadInput<double> u = QuadInput<double>::Zero();
  const double dt = 1e-3, T = 10.0;
  for (int k = 0; k < 10'000; ++k) x = rk4_step(plant, k * dt, x, u, dt);
  const double cx = v.Kfdx / v.mass, cz = v.Kfdz / v.mass;
  const double x_exact = 3.0 / cx * (1.0 - std::exp(-cx * T));
  const double z_exact = -kGravity * T / cz + kGravity / (cz * cz) * (1.0 - std::exp(-cz * T));
  CHECK(x[idx::x] == Approx(x_exact).epsilon(1e-10));
  CHECK(x[idx::z] == Approx(z_exact).epsilon(1e-10));
  CHECK(x[idx::vz] == Approx(-kGravity / cz * (1.0 - std::exp(-cz * T))).epsilon(1e-10));
  CHECK(x[idx::w1] == 0.0);  // a rotor at rest with V below β0/b stays at rest (SPEC §2)
}

TEST_CASE("Torque-free rotation keeps |J Omega| and the rotational energy", "[model]") {
  // With friction and rotor gyroscopic terms off, Euler's equations conserve the body-frame
  // angular momentum magnitude |JΩ| and the energy ½ Ωᵀ J Ω (Goldstein, Classical Mechanics §5.5).
  VehicleParams v = thesis_vehicle();
  v.Kfax = v.Kfay = v.Kfaz = 0.0;
  v.rotor_inertia = 0.0;
  v.Iy = 5.1e-3;  // asymmetric: all three Euler coupling terms active
  const QuadrotorPlant plant = QuadrotorPlant::nominal(v);
  QuadState<double> x = QuadState<double>::Zero();
  x[idx::p] = 0.3;
  x[idx::q] = 0.2;
  x[idx::r] = 1.5;
  auto momentum = [&](const QuadState<double>& s) {
    return Eigen::Vector3d(v.Ix * s[idx::p], v.Iy * s[idx::q], v.Iz * s[idx::r]).norm();
  };
  auto energy = [&](const QuadState<double>& s) {
    return 0.5 * (v.Ix * s[idx::p] * s[idx::p] + v.Iy * s[idx::q] * s[idx::q] +
                  v.Iz * s[idx::r] * s[idx::r]);
  };
  const double h0 = momentum(x), e0 = energy(x);
  for (int k = 0; k < 5000; ++k)
    x = rk4_step(plant, k * 1e-3, x, QuadInput<double>(QuadInput<double>::Zero()), 1e-3);
  CHECK(std::abs(momentum(x) / h0 - 1.0) < 1e-10);
  CHECK(std::abs(energy(x) / e0 - 1.0) < 1e-10);
  CHECK(std::abs(x[idx::q] - 0.2) > 1e-3);  // the rates did change: the test is not trivial
}

TEST_CASE("Jet derivatives of the dynamics equal central finite differences", "[model][autodiff]") {
  // Oracle: central differences with step h = 1e-6 (truncation O(h²) ≈ 1e-12 relative).
  VehicleParams v = thesis_vehicle();
  v.Iy = 4.4e-3;
  const QuadrotorPlant plant = QuadrotorPlant::nominal(v);
  QuadState<double> x0;
  x0 << 1.0, -2.0, 3.0, 0.4, -0.3, 0.2, 0.15, -0.2, 0.7, 0.6, -0.5, 0.35, 205.0, 190.0, 210.0,
      198.0;
  QuadInput<double> u0(6.9, 6.5, 7.1, 6.6);
  using J = LinearizationJet;
  QuadState<J> xj;
  QuadInput<J> uj;
  for (int i = 0; i < kStateSize; ++i) xj[i] = J(x0[i], i);
  for (int i = 0; i < kInputSize; ++i) uj[i] = J(u0[i], kStateSize + i);
  const QuadState<J> fj = plant.derivative(0.0, xj, uj);
  double worst = 0.0;
  for (int k = 0; k < kStateSize + kInputSize; ++k) {
    QuadState<double> xp = x0, xm = x0;
    QuadInput<double> up = u0, um = u0;
    const double h =
        1e-6 * std::max(1.0, k < kStateSize ? std::abs(x0[k]) : std::abs(u0[k - kStateSize]));
    if (k < kStateSize) {
      xp[k] += h;
      xm[k] -= h;
    } else {
      up[k - kStateSize] += h;
      um[k - kStateSize] -= h;
    }
    const QuadState<double> fd =
        (plant.derivative(0.0, xp, up) - plant.derivative(0.0, xm, um)) / (2 * h);
    for (int i = 0; i < kStateSize; ++i) {
      const double exact = fj[i].v[k];
      worst = std::max(worst, std::abs(exact - fd[i]) / std::max(1.0, std::abs(exact)));
    }
  }
  CHECK(worst < 1e-6);
  // Spot value: ∂ż̇/∂V has no direct path; ∂ω̇1/∂V1 = b exactly (2.37).
  CHECK(fj[idx::w1].v[kStateSize] == Approx(v.motor.b).epsilon(1e-15));
}

TEST_CASE("Allocation inverts (2.41) inside the rotor limits", "[model][allocation]") {
  const VehicleParams v = thesis_vehicle();
  const double w_max = max_rotor_speed(v.motor);
  const RotorVector<double> omega(190.0, 205.0, 212.0, 199.0);
  const VirtualInputs<double> u = virtual_inputs(v, omega);
  for (AllocationMode mode : {AllocationMode::kPrioritized, AllocationMode::kNaiveClamp}) {
    const AllocationResult<double> a = allocate(v, u, w_max * w_max, mode);
    CHECK_FALSE(a.limited);
    for (int i = 0; i < 4; ++i)
      CHECK(std::sqrt(a.omega_squared[i]) == Approx(omega[i]).epsilon(1e-12));
  }
}

TEST_CASE("Prioritized allocation gives up yaw before roll, pitch and thrust",
          "[model][allocation]") {
  // GIVEN hover thrust, a roll demand and 7x the available yaw torque (SPEC §4: Table 3.3's yaw
  // gains on a ψd edge), THEN the prioritized mixer delivers U1 and U2 exactly and as much yaw as
  // the rotors allow, while the naive clamp loses thrust and roll.
  const VehicleParams v = thesis_vehicle();
  const double w_max = max_rotor_speed(v.motor), s_max = w_max * w_max;
  const double yaw_max = 2.0 * v.drag_coefficient * s_max;
  const VirtualInputs<double> demand{v.mass * kGravity, 0.4, 0.0, 7.0 * yaw_max};
  const AllocationResult<double> p = allocate(v, demand, s_max, AllocationMode::kPrioritized);
  RotorVector<double> w = p.omega_squared.cwiseSqrt();
  VirtualInputs<double> got = virtual_inputs(v, w);
  CHECK(p.limited);
  CHECK(got.U1 == Approx(demand.U1).epsilon(1e-12));
  CHECK(got.U2 == Approx(demand.U2).epsilon(1e-12));
  CHECK(got.U4 > 0.0);
  CHECK(got.U4 < demand.U4);
  CHECK(p.omega_squared.maxCoeff() <= s_max * (1 + 1e-12));
  CHECK(p.omega_squared.minCoeff() >= 0.0);
  const AllocationResult<double> n = allocate(v, demand, s_max, AllocationMode::kNaiveClamp);
  got = virtual_inputs(v, RotorVector<double>(n.omega_squared.cwiseSqrt()));
  CHECK(std::abs(got.U1 - demand.U1) > 0.1);  // naive clamp: thrust changes by > 0.1 N
}
