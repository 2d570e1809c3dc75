#include "quadtune/model/sensing.hpp"

#include <sstream>

namespace quadtune {

std::span<const SensingField> sensing_fields() {
#define QT_FIELD(name, max)                                         \
  SensingField {                                                    \
#name, [](SensingParams & s) -> double& { return s.name; }, max \
  }
  static const SensingField kFields[] = {
      QT_FIELD(gyro_noise_density, kMaxNoise), QT_FIELD(gyro_bias_walk, kMaxNoise),
      QT_FIELD(attitude_noise_rad, kMaxNoise), QT_FIELD(position_noise_m, kMaxNoise),
      QT_FIELD(velocity_noise_m_s, kMaxNoise), QT_FIELD(estimate_lag_s, kMaxSensingDelayS),
      QT_FIELD(estimate_rate_hz, 1e5),         QT_FIELD(gyro_cutoff_hz, 1e5),
      QT_FIELD(dterm_cutoff_hz, 1e5),          QT_FIELD(motor_delay_s, kMaxSensingDelayS),
  };
#undef QT_FIELD
  return kFields;
}

std::string sensing_invalid(const SensingParams& s) {
  SensingParams c = s;
  for (const SensingField& f : sensing_fields()) {
    const double v = f.ref(c);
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
