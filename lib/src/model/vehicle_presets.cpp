#include "quadtune/model/vehicle_presets.hpp"

#include <array>
#include <cmath>
#include <numbers>

namespace quadtune {
namespace {

// PX4's Holybro X500 as its Gazebo simulation models it: PX4-gazebo-models (the PX4-Autopilot
// submodule Tools/simulation/gz), models/x500_base/model.sdf (body and rotor links) and
// models/x500/model.sdf (the four MulticopterMotorModel plugins).
VehicleParams x500() {
  VehicleParams v;
  v.mass = 2.0;  // x500_base base_link <mass>; the four rotor links (16.1 g each) left out
  v.Ix = 0.02166666666666667;  // base_link <ixx>
  v.Iy = 0.02166666666666667;  // <iyy>
  v.Iz = 0.04000000000000001;  // <izz>
  // Rotors at (±0.174, ±0.174) m (x500_base rotor_0 … rotor_3 <pose>): d = 0.174 √2.
  v.arm_length = 0.174 * std::sqrt(2.0);
  v.layout =
      x_layout();  // rotor_0 front-right ccw, 1 rear-left ccw, 2 front-left cw, 3 rear-right cw
  v.lift_coefficient = 8.54858e-06;          // <motorConstant> [N/(rad/s)^2]
  v.drag_coefficient = 0.016 * 8.54858e-06;  // <momentConstant> 0.016 m times the thrust constant
  v.rotor_inertia = 2.649858234714004e-05;   // rotor link <izz> [kg m^2]
  // The model has no body drag; its rotor drag, <rotorDragCoefficient> 8.06428e-05 N s/m per
  // rad/s of each rotor against the in-plane airspeed, is taken at hover: 4 × 8.06428e-05 ×
  // 757 rad/s. No vertical or rotational drag in the model.
  v.Kfdx = v.Kfdy = 4.0 * 8.06428e-05 * 757.0;
  v.Kfdz = 0.0;
  v.Kfax = v.Kfay = v.Kfaz = 0.0;
  v.motor.model = RotorModel::kFirstOrder;
  v.motor.time_constant_up_s = 0.0125;   // <timeConstantUp>
  v.motor.time_constant_down_s = 0.025;  // <timeConstantDown>
  v.motor.max_speed_rad_s = 1000.0;      // <maxRotVelocity>
  // What PX4 puts between the x500 and its controllers. Its gyro filters (PX4-Autopilot
  // src/modules/sensors/vehicle_angular_velocity/imu_gyro_parameters.c, commit 050fa47):
  // IMU_GYRO_CUTOFF and IMU_DGYRO_CUTOFF 30 Hz, each a 2nd-order Butterworth; ours are first
  // order at 30/√2 Hz, the cutoff with the same phase lag at low frequency (√2 ω/ωc).
  SensingParams& s = v.sensing;
  s.gyro_cutoff_hz = 30.0 / std::sqrt(2.0);
  s.dterm_cutoff_hz = 30.0 / std::sqrt(2.0);
  // The position loop runs on EKF2's output, every EKF2_PREDICT_US = 10 000 µs (ekf2_params.c);
  // the output predictor leaves no lag to speak of.
  s.estimate_rate_hz = 100.0;
  // The Gazebo IMU is noiseless; a flying X500's is not: the ICM-42688-P of its Pixhawk 6C has
  // 0.0028 °/s/√Hz (TDK datasheet DS-000347), and EKF2 assumes a bias walk of EKF2_GYR_B_NOISE
  // = 1e-3 rad/s².
  s.gyro_noise_density = 0.0028 * std::numbers::pi / 180.0;
  s.gyro_bias_walk = 1e-3;
  // Assumed, not published: an EKF2 estimate aided by RTK GNSS or motion capture.
  s.position_noise_m = 0.01;
  s.velocity_noise_m_s = 0.02;
  // Assumed: one rate-loop period (IMU_GYRO_RATEMAX = 400 Hz) from the rate controller through
  // the control allocator to the ESCs.
  s.motor_delay_s = 0.0025;
  return v;
}

// The Crazyflie 2.x. Bitcraze: 27 g, 92 mm motor to motor diagonally (the Crazyflie 2.0 product
// page); its thrust and RPM table (crazyflie-firmware docs, "PWM to Thrust", 2015
// measurements) and its blog "Measuring propeller RPM, part 3" (2015-02): "from zero to 25k rpm
// in about" 0.18 s, the fall "quite similar" to the rise. Förster, "System Identification
// of the Crazyflie 2.0 Nano Quadrocopter", ETH Zurich 2015: inertia, the torque-to-thrust ratio and
// the drag.
VehicleParams crazyflie() {
  VehicleParams v;
  v.mass = 0.027;        // Bitcraze: 27 g
  v.Ix = 1.395e-5;       // Förster: Ixx [kg m^2]
  v.Iy = 1.436e-5;       // Förster: Iyy
  v.Iz = 2.173e-5;       // Förster: Izz
  v.arm_length = 0.046;  // Bitcraze: 92 mm between opposite motors
  // Least squares of thrust = 4 kF ω² over the ten rows of Bitcraze's table up to 62.5 % PWM
  // (4485 rpm, 1.6 g … 18179 rpm, 32.8 g); it fits each row within 1 g.
  v.lift_coefficient = 2.1603e-08;                // [N/(rad/s)^2]
  v.drag_coefficient = 0.005964552 * 2.1603e-08;  // Förster: torque 0.005964552 m × thrust
  v.rotor_inertia = 0.0;  // not identified; the gyroscopic terms are left out
  // Förster's drag, proportional to the sum of the rotor speeds (−9.1785e-7 N s/m per rad/s in
  // x and y, −10.311e-7 in z), taken at hover: 4 × 1751 rad/s.
  v.Kfdx = v.Kfdy = 9.1785e-7 * 4.0 * 1751.0;
  v.Kfdz = 10.311e-7 * 4.0 * 1751.0;
  v.Kfax = v.Kfay = v.Kfaz = 0.0;
  // Bitcraze's motors M1 … M4: front-right, rear-right, rear-left, front-left; M1 and M3 one
  // yaw sign, M2 and M4 the other (the firmware's power distribution). Which way each turns is
  // this preset's convention, not a published figure.
  const double a = 0.046 / std::sqrt(2.0);
  v.layout = custom_layout({a, -a, -a, a}, {-a, -a, a, a}, {1.0, -1.0, 1.0, -1.0}, v.arm_length);
  v.motor.model = RotorModel::kFirstOrder;
  // 0 → 25 000 rpm in about 0.18 s: four time constants (98 %) of 0.045 s; the same falling.
  v.motor.time_constant_up_s = 0.045;
  v.motor.time_constant_down_s = 0.045;
  v.motor.max_speed_rad_s = 25000.0 * 2.0 * 3.14159265358979323846 / 60.0;  // 2618 rad/s
  // crazyflie-firmware (src/hal/src/sensors_bmi088_bmp3xx.c): GYRO_LPF_CUTOFF_FREQ 80 Hz, a
  // 2nd-order filter (lpf2p); ours first order at 80/√2 Hz (the same low-frequency lag). Its
  // rate PID's D-term filter is off by default (ATTITUDE_RATE_LPF_ENABLE false). Its position
  // controller runs at RATE_100_HZ (stabilizer_types.h).
  SensingParams& s = v.sensing;
  s.gyro_cutoff_hz = 80.0 / std::sqrt(2.0);
  s.estimate_rate_hz = 100.0;
  // The BMI088's gyro: 0.014 °/s/√Hz (Bosch datasheet BST-BMI088-DS001).
  s.gyro_noise_density = 0.014 * std::numbers::pi / 180.0;
  // Assumed, not published: a Lighthouse or motion-capture estimate.
  s.position_noise_m = 0.002;
  s.velocity_noise_m_s = 0.01;
  return v;
}

constexpr std::array<std::string_view, 3> kNames = {"thesis", "x500", "crazyflie"};

}  // namespace

std::optional<VehicleParams> vehicle_preset(std::string_view name) {
  if (name == "thesis") return thesis_vehicle();
  if (name == "x500") return x500();
  if (name == "crazyflie") return crazyflie();
  return std::nullopt;
}

std::span<const std::string_view> vehicle_preset_names() {
  return kNames;
}

}  // namespace quadtune
