// Plant mass as a function of time (thesis ch. 4: battery drain, payload drop).
//
//   MassProfile::constant(0.486)
//   MassProfile::ramp(0.60, 0.50, 0.0, 50.0)   // linear from 0.60 kg at 0 s to 0.50 kg at 50 s
//   MassProfile::step(0.60, 0.45, 20.0)        // payload of 0.15 kg dropped at 20 s
#pragma once

namespace quadtune {

struct MassProfile {
  enum class Kind { kConstant, kRamp, kStep };
  Kind kind = Kind::kConstant;
  double initial_kg = 0.486;
  double final_kg = 0.486;
  double start_s = 0.0;  // ramp start or step time
  double end_s = 0.0;    // ramp end

  static MassProfile constant(double m) { return {Kind::kConstant, m, m, 0.0, 0.0}; }
  static MassProfile ramp(double m0, double m1, double t0, double t1) {
    return {Kind::kRamp, m0, m1, t0, t1};
  }
  static MassProfile step(double m0, double m1, double t) { return {Kind::kStep, m0, m1, t, t}; }

  // Mass [kg] at time t [s]. Every RK4 stage asks: tests in order of how often, no jump table.
  double at(double t) const {
    if (kind == Kind::kConstant) return initial_kg;
    if (kind == Kind::kStep) return t < start_s ? initial_kg : final_kg;
    if (t <= start_s) return initial_kg;  // a ramp
    if (t >= end_s) return final_kg;
    return initial_kg + (final_kg - initial_kg) * (t - start_s) / (end_s - start_s);
  }
};

}  // namespace quadtune
