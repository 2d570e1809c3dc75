#include "quadtune/model/sensing.hpp"

#include <sstream>

namespace quadtune {

std::span<const SensingField> sensing_fields() {
  using S = SensingParams;
  static const SensingField kFields[] = {
      {"gyro_noise_density", &S::gyro_noise_density, kMaxNoise},
      {"gyro_bias_walk", &S::gyro_bias_walk, kMaxNoise},
      {"attitude_noise_rad", &S::attitude_noise_rad, kMaxNoise},
      {"position_noise_m", &S::position_noise_m, kMaxNoise},
      {"velocity_noise_m_s", &S::velocity_noise_m_s, kMaxNoise},
      {"estimate_lag_s", &S::estimate_lag_s, kMaxSensingDelayS},
      {"estimate_rate_hz", &S::estimate_rate_hz, 1e5},
      {"gyro_cutoff_hz", &S::gyro_cutoff_hz, 1e5},
      {"dterm_cutoff_hz", &S::dterm_cutoff_hz, 1e5},
      {"motor_delay_s", &S::motor_delay_s, kMaxSensingDelayS},
  };
  return kFields;
}

std::string sensing_invalid(const SensingParams& s) {
  for (const SensingField& f : sensing_fields()) {
    const double v = s.*f.member;
    if (!(std::isfinite(v) && v >= 0.0 && v <= f.max)) {
      std::ostringstream why;
      why << "sensing." << f.name << ": expected a number in [0, " << f.max << "], got " << v;
      return why.str();
    }
  }
  return {};
}

std::string sensing_problem(const SensingParams& s, double T) {
  std::ostringstream why;
  const double nyquist_hz = 0.5 / T;
  const auto above = [&](const char* name, double hz) {
    if (hz > 0.0 && hz >= nyquist_hz)
      why << name << " " << hz << " Hz is not below the controller's Nyquist "
          << "frequency " << nyquist_hz << " Hz (controller period " << T << " s)";
  };
  above("gyro_cutoff_hz", s.gyro_cutoff_hz);
  if (why.tellp() == 0) above("dterm_cutoff_hz", s.dterm_cutoff_hz);
  if (why.tellp() == 0) above("estimate_rate_hz", s.estimate_rate_hz);
  if (why.tellp() == 0 && delay_periods(s, T) > kMaxDelayPeriods)
    why << "motor_delay_s " << s.motor_delay_s << " s is more than " << kMaxDelayPeriods
        << " controller periods of " << T << " s";
  return why.str();
}

}  // namespace quadtune
