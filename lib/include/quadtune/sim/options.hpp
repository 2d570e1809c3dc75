// Options and outcome of a closed-loop simulation.
#pragma once

#include <string_view>

namespace quadtune {

enum class Integrator {
  kRk4,            // fixed-step classical Runge–Kutta (default)
  kDormandPrince,  // adaptive 5(4) between controller ticks: the accuracy oracle
};

// Bounds on the work a user can ask for: the smallest step, and the most
// integration steps one run may take (about 7 s of one core at 3 M steps/s).
inline constexpr double kMinStepS = 1e-5;       // [s]
inline constexpr double kMaxStepsPerRun = 2e7;  // duration_s / dt_s
// The most integration steps one batch may take: one tuning evaluation (scenarios × plants), the
// validation flights, or a whole batch comparison — about an hour of one core.
inline constexpr double kMaxStepsPerBatch = 1e10;

class TrajectorySink;  // trajectory.hpp

struct SimulationOptions {
  double dt_s = 1e-3;               // integration step [s]
  int controller_period_steps = 1;  // controller runs every N steps, zero-order hold between
  Integrator integrator = Integrator::kRk4;
  double oracle_relative_tolerance = 1e-11;  // Dormand–Prince only
  double max_position_error_m = 100.0;       // a run farther than this from the reference failed
  double max_attitude_deg = 89.0;            // |φ| or |θ| at or beyond this: failed (SPEC §1)
  int log_every_steps = 0;                   // trajectory decimation; 0 = no trajectory
  // Not owned. Where the trajectory's rows go as they are flown (a file being written); null:
  // the run keeps them all in its Trajectory.
  TrajectorySink* trajectory_sink = nullptr;
};

enum class FailureKind { kNone, kNonFinite, kAttitudeLimit, kPositionError };

inline std::string_view failure_name(FailureKind f) {
  switch (f) {
    case FailureKind::kNone:
      return "none";
    case FailureKind::kNonFinite:
      return "non-finite state";
    case FailureKind::kAttitudeLimit:
      return "roll or pitch beyond the attitude limit";
    case FailureKind::kPositionError:
      return "position error beyond the bound";
  }
  return "?";
}

// Failures are values (DESIGN principle 7).
struct RunStatus {
  bool failed = false;
  FailureKind failure = FailureKind::kNone;
  double failure_time_s = -1.0;
  long steps = 0;  // integration steps taken
};

}  // namespace quadtune
