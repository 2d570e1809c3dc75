// Vehicle presets, rotor layouts and the first-order rotor model (issue "Real airframes").
// Oracles: the figures the presets' sources imply (PX4's x500 Gazebo model, Bitcraze's thrust
// table), torques summed from rotor positions by hand, the closed-form step response of a
// first-order lag, and the thesis vehicle's reports, which must not move.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "quadtune/io/config.hpp"
#include "quadtune/io/input_error.hpp"
#include "quadtune/linear/hover_model.hpp"
#include "quadtune/model/allocation.hpp"
#include "quadtune/model/quadrotor.hpp"
#include "quadtune/model/trim.hpp"
#include "quadtune/model/vehicle_presets.hpp"
#include "quadtune/sim/rk4.hpp"

using namespace quadtune;

TEST_CASE("The presets' hover trims are the figures their sources imply", "[model][vehicle]") {
  // x500: ω_h = sqrt(m g / (4 k_F)) with m = 2.0 kg and motorConstant 8.54858e-06 (x500
  // model.sdf): sqrt(2.0 · 9.81 / 3.419432e-05) = 757.48 rad/s, a command of 0.7575 of its
  // 1000 rad/s maxRotVelocity.
  const VehicleParams x500 = *vehicle_preset("x500");
  const HoverTrim t = hover_trim(x500);
  CHECK(t.rotor_speed_rad_s == Approx(757.48).margin(0.01));
  CHECK(t.voltage == Approx(0.75748).margin(1e-5));
  // Crazyflie: 27 g needs 27 g of thrust; Bitcraze's table has 24.4 g at 15 924 rpm and 28.6 g
  // at 17 174 rpm, so about 16 698 rpm = 1748.6 rad/s by linear interpolation. The preset's
  // least-squares thrust constant puts hover within 1 % of it.
  const HoverTrim cf = hover_trim(*vehicle_preset("crazyflie"));
  const double table_rpm = 15924.0 + (27.0 - 24.4) / (28.6 - 24.4) * (17174.0 - 15924.0);
  CHECK(cf.rotor_speed_rad_s == Approx(table_rpm * 2.0 * M_PI / 60.0).epsilon(0.01));
  // The thesis vehicle's, SPEC §3: ωh ≈ 199.85 rad/s, Vh ≈ 6.739 V.
  const HoverTrim th = hover_trim(*vehicle_preset("thesis"));
  CHECK(th.rotor_speed_rad_s == Approx(199.85).margin(0.01));
  CHECK(th.voltage == Approx(6.739).margin(0.001));
  std::string why;
  for (std::string_view name : vehicle_preset_names()) {
    INFO(name);
    CHECK(validate(*vehicle_preset(name), &why));
  }
}

TEST_CASE("An X layout's torques are the sums over its rotors' positions", "[model][vehicle]") {
  // x500 rotors (x500_base model.sdf poses, FLU): 0 (0.174, −0.174) ccw, 1 (−0.174, 0.174) ccw,
  // 2 (0.174, 0.174) cw, 3 (−0.174, −0.174) cw; a ccw rotor's drag yaws the body clockwise.
  const VehicleParams v = *vehicle_preset("x500");
  const double x[4] = {0.174, -0.174, 0.174, -0.174}, y[4] = {-0.174, 0.174, 0.174, -0.174};
  const double spin[4] = {-1.0, -1.0, 1.0, 1.0};
  const RotorVector<double> w(700.0, 740.0, 760.0, 800.0);
  double tx = 0.0, ty = 0.0, tz = 0.0, f = 0.0;
  for (int i = 0; i < 4; ++i) {
    const double F = v.lift_coefficient * w[i] * w[i];
    f += F;
    tx += y[i] * F;  // r × F with F along +z: (y F, −x F, 0)
    ty += -x[i] * F;
    tz += spin[i] * 0.016 * F;  // momentConstant × thrust
  }
  const VirtualInputs<double> u = virtual_inputs(v, w);
  CHECK(u.U1 == Approx(f).epsilon(1e-12));
  CHECK(v.arm_length * u.U2 == Approx(tx).epsilon(1e-12));
  CHECK(v.arm_length * u.U3 == Approx(ty).epsilon(1e-12));
  CHECK(u.U4 == Approx(tz).epsilon(1e-12));
  // The plant's rigid body sees the same torques: ṗ Ix = τx at zero body rates and Jr Ω̄ q = 0.
  QuadrotorPlant plant = QuadrotorPlant::nominal(v);
  QuadState<double> s = QuadState<double>::Zero();
  s.tail<4>() = w;
  const QuadInput<double> u_hold = QuadInput<double>::Constant(0.7);
  const QuadState<double> ds = plant.derivative(0.0, s, u_hold);
  CHECK(ds[idx::p] * v.Ix == Approx(tx).epsilon(1e-12));
  CHECK(ds[idx::q] * v.Iy == Approx(ty).epsilon(1e-12));
  CHECK(ds[idx::r] * v.Iz == Approx(tz).epsilon(1e-12));
}

TEST_CASE("Allocation inverts every layout's map within the rotors' range", "[model][vehicle]") {
  for (std::string_view name : vehicle_preset_names()) {
    const VehicleParams v = *vehicle_preset(name);
    const double w_max = max_rotor_speed(v.motor), smax = w_max * w_max;
    // A demand the rotors can meet: hover thrust with a little of each torque.
    const RotorVector<double> w0 = RotorVector<double>::Constant(0.6 * w_max);
    VirtualInputs<double> u = virtual_inputs(v, w0);
    const VirtualInputs<double> small = virtual_inputs(
        v, RotorVector<double>(0.62 * w_max, 0.58 * w_max, 0.61 * w_max, 0.59 * w_max));
    u.U2 = small.U2, u.U3 = small.U3, u.U4 = small.U4;
    for (AllocationMode mode : {AllocationMode::kPrioritized, AllocationMode::kNaiveClamp}) {
      const AllocationResult<double> a = allocate(v, u, smax, mode);
      INFO(name << (mode == AllocationMode::kNaiveClamp ? ", naive" : ", prioritized"));
      CHECK_FALSE(a.limited);
      const VirtualInputs<double> back =
          virtual_inputs(v, RotorVector<double>(a.omega_squared.cwiseSqrt()));
      CHECK(back.U1 == Approx(u.U1).epsilon(1e-9));
      CHECK(back.U2 == Approx(u.U2).epsilon(1e-9).margin(1e-12));
      CHECK(back.U3 == Approx(u.U3).epsilon(1e-9).margin(1e-12));
      CHECK(back.U4 == Approx(u.U4).epsilon(1e-9).margin(1e-15));
    }
    INFO(name);
    // Too much roll: the prioritized inverse keeps every rotor in range and says it limited.
    VirtualInputs<double> hard = u;
    hard.U2 = 2.0 * u.U1;  // a roll torque of twice the collective thrust at the arm
    const AllocationResult<double> a = allocate(v, hard, smax, AllocationMode::kPrioritized);
    CHECK(a.limited);
    for (int i = 0; i < 4; ++i) {
      CHECK(a.omega_squared[i] >= 0.0);
      CHECK(a.omega_squared[i] <= smax * (1.0 + 1e-12));
    }
  }
}

TEST_CASE("A first-order rotor follows its command as ω_cmd + (ω0 − ω_cmd) e^(−t/τ)",
          "[model][vehicle]") {
  // The x500's τ_up = 0.0125 s rising and τ_down = 0.025 s falling (x500 model.sdf), each
  // integrated over 0.1 s at 0.1 ms by RK4 (error O(dt⁴)).
  QuadrotorPlant plant = QuadrotorPlant::nominal(*vehicle_preset("x500"));
  for (double command : {0.9, 0.3}) {
    const double w0 = 600.0, w_cmd = command * 1000.0;
    const double tau = w_cmd > w0 ? 0.0125 : 0.025;
    QuadState<double> x = hover_trim(plant.params).state;
    x.tail<4>().setConstant(w0);
    x[idx::z] = 100.0;
    const QuadInput<double> u = QuadInput<double>::Constant(command).eval();
    const double dt = 1e-4;
    for (int k = 0; k < 1000; ++k)
      x = rk4_step(plant, k * dt, x, u, dt, QuadrotorPlant::attitude_trig(x));
    const double expected = w_cmd + (w0 - w_cmd) * std::exp(-0.1 / tau);
    INFO("command " << command);
    for (int i = 0; i < 4; ++i) CHECK(x[idx::w1 + i] == Approx(expected).epsilon(1e-9));
  }
}

TEST_CASE("The linear model's rotor poles are the rotor model's time constants",
          "[linear][vehicle]") {
  // Each rotor row decouples at hover: ∂ω̇/∂ω = −1/τ_up = −80 1/s for the x500 (the linear model
  // takes the rising branch), −(β1 + 2 β2 ωh) = −10.94 1/s for the thesis motor (SPEC §3: τ ≈
  // 0.091 s).
  const OpenLoopModel x500 = open_loop_model(QuadrotorPlant::nominal(*vehicle_preset("x500")), {});
  const OpenLoopModel thesis = open_loop_model(QuadrotorPlant::nominal(thesis_vehicle()), {});
  for (int i = 0; i < 4; ++i) {
    CHECK(x500.sys.A(idx::w1 + i, idx::w1 + i) == Approx(-80.0).epsilon(1e-12));
    CHECK(x500.sys.B(idx::w1 + i, i) == Approx(80.0 * 1000.0).epsilon(1e-12));  // ω_max/τ_up
    CHECK(thesis.sys.A(idx::w1 + i, idx::w1 + i) ==
          Approx(-(6.0612 + 2.0 * 0.0122 * 199.85)).epsilon(1e-4));
  }
  CHECK(x500.equilibrium_residual < 1e-9);
}

TEST_CASE("A vehicle in a config: a preset name, or fields over a base preset", "[io][vehicle]") {
  const Config named = parse_config(nlohmann::json::parse(R"({"vehicle": "x500"})"), "c.json");
  CHECK(named.mission.vehicle.mass == 2.0);
  CHECK(named.mission.vehicle.layout.frame == RotorFrame::kX);
  const Config over =
      parse_config(nlohmann::json::parse(R"({"vehicle": {"base": "x500", "mass": 2.4,
                                            "motor": {"time_constant_up_s": 0.02}}})"),
                   "c.json");
  CHECK(over.mission.vehicle.mass == 2.4);
  CHECK(over.mission.vehicle.motor.time_constant_up_s == 0.02);
  CHECK(over.mission.vehicle.motor.model == RotorModel::kFirstOrder);
  // A custom layout: the x500's own rotor positions give the X layout's arms.
  const Config custom = parse_config(nlohmann::json::parse(R"({"vehicle": {"base": "x500",
      "layout": {"rotors": [{"x_m": 0.174, "y_m": -0.174, "yaw_sign": -1},
                            {"x_m": -0.174, "y_m": 0.174, "yaw_sign": -1},
                            {"x_m": 0.174, "y_m": 0.174, "yaw_sign": 1},
                            {"x_m": -0.174, "y_m": -0.174, "yaw_sign": 1}]}}})"),
                                     "c.json");
  for (int i = 0; i < 4; ++i) {
    CHECK(custom.mission.vehicle.layout.roll[i] == Approx(x_layout().roll[i]).epsilon(1e-12));
    CHECK(custom.mission.vehicle.layout.pitch[i] == Approx(x_layout().pitch[i]).epsilon(1e-12));
  }
  // Refusals name the file and the JSON path.
  const auto refused = [](const char* text, const char* path) {
    try {
      parse_config(nlohmann::json::parse(text), "c.json");
      FAIL("accepted " << text);
    } catch (const InputError& e) {
      INFO(e.what());
      CHECK(std::string(e.what()).find(path) != std::string::npos);
    }
  };
  refused(R"({"vehicle": "x5000"})", "c.json: /vehicle");
  refused(R"({"vehicle": {"base": "x500", "motor": {"time_constant_up_s": 0}}})",
          "/vehicle/motor/time_constant_up_s");
  refused(R"({"vehicle": {"base": "x500", "motor": {"time_constant_down_s": 2}}})",
          "/vehicle/motor/time_constant_down_s");
  refused(R"({"vehicle": {"motor": {"model": "jet"}}})", "/vehicle/motor/model");
  refused(R"({"vehicle": {"layout": "h"}})", "/vehicle/layout");
  refused(R"({"vehicle": {"layout": {"rotors": [{"x_m": 0.2, "y_m": 0, "yaw_sign": 1},
      {"x_m": 0.2, "y_m": 0, "yaw_sign": -1}, {"x_m": -0.2, "y_m": 0, "yaw_sign": 1},
      {"x_m": -0.2, "y_m": 0, "yaw_sign": -1}]}}})",
          "/vehicle/layout/rotors");  // two pairs of coincident rotors
  refused(R"({"vehicle": {"layout": {"rotors": [{"x_m": 0.3, "y_m": 0, "yaw_sign": 1},
      {"x_m": 0, "y_m": 0.25, "yaw_sign": -1}, {"x_m": -0.25, "y_m": 0, "yaw_sign": 1},
      {"x_m": 0, "y_m": -0.25, "yaw_sign": -1}]}}})",
          "/vehicle/layout/rotors");  // centre of mass off the rotors' centroid
  refused(R"({"vehicle": {"layout": {"rotors": [{"x_m": 0.25, "y_m": 0, "yaw_sign": 2},
      {"x_m": 0, "y_m": 0.25, "yaw_sign": -1}, {"x_m": -0.25, "y_m": 0, "yaw_sign": 1},
      {"x_m": 0, "y_m": -0.25, "yaw_sign": -1}]}}})",
          "/vehicle/layout/rotors/0/yaw_sign");
}
