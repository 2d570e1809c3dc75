// The one table of control laws (DESIGN principle 8): which laws exist, what the
// command line calls them, their named gains with defaults and bounds, which scenarios they fly,
// how they are linearized and differentiated, and the one place where a law's concrete class is
// chosen and built. Simulation, tuning, linearization, the batch comparison and the reports ask
// this table; nothing else switches on the law.
//
// A *controller* is what the user picks (`--controller pid|backstepping|adaptive`); a *law* is
// what flies. `adaptive` is resolved here, once: adaptive backstepping on quadrotor scenarios,
// MRAC on mrac-*, adaptive sliding-mode rotor control on rotor-asmc.
//
//   const LawEntry& law = law_of(ControllerKind::kAdaptive, ScenarioKind::kMrac);  // "mrac"
//   NamedGains g = law.default_gains();
//   QuadrotorRun r = with_quadrotor_law(config, vehicle, reference, gains,
//                                       [&](auto& c) { return simulate_quadrotor(...); });
#pragma once

#include <algorithm>
#include <array>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "quadtune/autodiff.hpp"
#include "quadtune/control/adaptive_backstepping.hpp"
#include "quadtune/control/backstepping.hpp"
#include "quadtune/control/cascade_pid.hpp"
#include "quadtune/control/mrac.hpp"
#include "quadtune/control/named_gains.hpp"
#include "quadtune/control/rotor_asmc.hpp"
#include "quadtune/lanes.hpp"
#include "quadtune/model/scalar_plants.hpp"
#include "quadtune/reference/scenario.hpp"

namespace quadtune {

enum class ControllerKind { kPid, kBackstepping, kAdaptive };

// What a mission says about its controller; the law-specific options and the rotor drive that
// every quadrotor law shares (merged into the law's options by with_quadrotor_law, nowhere else).
struct ControllerConfig {
  ControllerKind kind = ControllerKind::kPid;
  CascadePidOptions pid;             // PID-specific options (tilt limit, gravity feed-forward)
  BacksteppingOptions backstepping;  // backstepping; also the adaptive controller's outer loops
  RotorDriveOptions drive;           // shared: allocation mode, rotor speed loop gain, ideal rotors
};

// How the linear analysis at hover treats a law.
enum class Linearization {
  kContinuousJet,  // plant + law differentiated by ceres::Jet: continuous-time L(s)
  kSampledData,    // the one-step map over the controller period: discrete-time L(z)
  kNone,           // single-state examples: no hover
};

struct LawEntry {
  std::string_view name;      // in reports: "cascade-pid", "backstepping", ...
  ControllerKind controller;  // the --controller that flies it
  ScenarioKind scenarios;     // the scenarios it flies
  NamedGains (*default_gains)();
  Linearization linearization;
  bool jet_gradient;  // the tuner's J is differentiated exactly through ceres::Jet
  // Adaptation gains set to 0 to linearize with the estimates frozen at their values.
  std::vector<std::string_view> adaptation_gains;
};

// Every law, in a fixed order: cascade-pid, backstepping, adaptive-backstepping, mrac,
// rotor-asmc.
const std::vector<LawEntry>& laws();

// The law that `kind` flies on scenarios of `scenario` kind (the one resolution of "adaptive").
// For a controller that does not fly them (controller_flies is false; the tools refuse it),
// the scenario's own law.
const LawEntry& law_of(ControllerKind kind, ScenarioKind scenario);
bool controller_flies(ControllerKind kind, const Scenario& s);

// The controllers and their command-line names: pid, backstepping, adaptive.
const std::vector<ControllerKind>& controller_kinds();
std::string_view controller_name(ControllerKind k);
bool parse_controller_name(std::string_view name, ControllerKind* out);  // false if unknown
std::string controller_names_help();  // "pid, backstepping or adaptive"

// The controller a scenario flies when none is named: the single-state examples fly their
// own adaptive law, quadrotor scenarios the cascade PID.
ControllerKind default_controller(ScenarioKind scenario);

// A law's options with the shared rotor drive merged in (the one place that does it).
inline CascadePidOptions pid_options(const ControllerConfig& c) {
  CascadePidOptions o = c.pid;
  o.drive = c.drive;
  return o;
}
inline BacksteppingOptions backstepping_options(const ControllerConfig& c) {
  BacksteppingOptions o = c.backstepping;
  o.drive = c.drive;
  return o;
}

// Builds the quadrotor law of `c` (its options with c.drive merged in) for `reference` with
// `gains`, and returns f(law). The one place where the concrete class of a law is chosen.
template <typename F>
decltype(auto) with_quadrotor_law(const ControllerConfig& c, const VehicleParams& nominal,
                                  const QuadReference& reference, const NamedGains& gains, F&& f) {
  if (c.kind == ControllerKind::kPid) {
    CascadePid law(nominal, reference, gains, pid_options(c));
    return f(law);
  }
  if (c.kind == ControllerKind::kBackstepping) {
    Backstepping law(nominal, reference, gains, backstepping_options(c));
    return f(law);
  }
  AdaptiveBackstepping law(nominal, reference, gains, backstepping_options(c));
  return f(law);
}

// Whether Law has an instance in scalar T (its .cpp's explicit instances): double, the ensemble
// lanes, ClosedLoopJet and FewGainsJet for every law, a gradient's Jet only for the law it is
// sized for.
template <typename T>
inline constexpr bool kIsGradientJet =
    std::is_same_v<T, GradientJet<CascadePidT>> || std::is_same_v<T, GradientJet<BacksteppingT>> ||
    std::is_same_v<T, GradientJet<AdaptiveBacksteppingT>>;
template <template <typename> class Law, typename T>
inline constexpr bool kLawBuiltFor = !kIsGradientJet<T> || std::is_same_v<T, GradientJet<Law>>;
static_assert(!kIsGradientJet<FewGainsJet>, "FewGainsJet must not be a law's own gradient Jet");

// The same for any scalar T: `gains` are the law's gains in its default_gains() order (all of
// them), as T — with T = GradientJet<Law> they carry the derivative directions of a gradient.
// Throws std::invalid_argument for a gradient Jet that is another law's.
template <typename T, typename F>
decltype(auto) with_quadrotor_law(const ControllerConfig& c, const VehicleParams& nominal,
                                  const QuadReference& reference, std::span<const T> gains, F&& f) {
  auto first = [&]<size_t N>(std::integral_constant<size_t, N>) {
    if (gains.size() != N) throw std::invalid_argument("with_quadrotor_law: wrong gain count");
    std::array<T, N> a;
    std::copy_n(gains.begin(), N, a.begin());
    return a;
  };
  if (c.kind == ControllerKind::kPid) {
    if constexpr (kLawBuiltFor<CascadePidT, T>) {
      CascadePidT<T> law(nominal, reference,
                         first(std::integral_constant<size_t, CascadePidT<T>::kGains>{}),
                         pid_options(c));
      return f(law);
    }
  } else if (c.kind == ControllerKind::kBackstepping) {
    if constexpr (kLawBuiltFor<BacksteppingT, T>) {
      BacksteppingT<T> law(nominal, reference,
                           first(std::integral_constant<size_t, BacksteppingT<T>::kGains>{}),
                           backstepping_options(c));
      return f(law);
    }
  } else if constexpr (kLawBuiltFor<AdaptiveBacksteppingT, T>) {
    AdaptiveBacksteppingT<T> law(
        nominal, reference,
        first(std::integral_constant<size_t, AdaptiveBacksteppingT<T>::kGains>{}),
        backstepping_options(c));
    return f(law);
  }
  throw std::invalid_argument("with_quadrotor_law: a gradient Jet sized for another law");
}

// Calls f(std::type_identity<J>{}) with J = GradientJet<Law> for the quadrotor law of `kind`:
// the Jet its gains' gradient is flown in (autodiff.hpp).
template <typename F>
decltype(auto) with_gradient_jet(ControllerKind kind, F&& f) {
  if (kind == ControllerKind::kPid) return f(std::type_identity<GradientJet<CascadePidT>>{});
  if (kind == ControllerKind::kBackstepping)
    return f(std::type_identity<GradientJet<BacksteppingT>>{});
  return f(std::type_identity<GradientJet<AdaptiveBacksteppingT>>{});
}

// The same for a gradient with respect to `free_gains` of the law's gains: FewGainsJet when
// they fit in it, otherwise the law's GradientJet.
template <typename F>
decltype(auto) with_gradient_jet(ControllerKind kind, std::size_t free_gains, F&& f) {
  if (free_gains <= static_cast<std::size_t>(FewGainsJet::DIMENSION))
    return f(std::type_identity<FewGainsJet>{});
  return with_gradient_jet(kind, std::forward<F>(f));
}

// Builds the ensemble instance (plants in SIMD lanes, sim/ensemble_flight.hpp) of c's
// law with `gains` in every lane and returns f(law). Every quadrotor law has one.
template <typename F>
decltype(auto) with_ensemble_law(const ControllerConfig& c, const VehicleParams& nominal,
                                 const QuadReference& reference, const NamedGains& gains, F&& f) {
  if (c.kind == ControllerKind::kPid) {
    CascadePidT<EnsembleScalar> law(nominal, reference, gains, pid_options(c));
    return f(law);
  }
  if (c.kind == ControllerKind::kBackstepping) {
    BacksteppingT<EnsembleScalar> law(nominal, reference, gains, backstepping_options(c));
    return f(law);
  }
  AdaptiveBacksteppingT<EnsembleScalar> law(nominal, reference, gains, backstepping_options(c));
  return f(law);
}

// Builds the single-state example law of scenario s — MRAC on mrac-* (plant ẏ = y + 3u,
// SPEC §4.4), adaptive sliding-mode rotor control on rotor-asmc (the scenario's motor) — and
// returns f(plant, law, initial_state, state_name). The one place their classes are chosen.
template <typename F>
decltype(auto) with_tracking_law(const Scenario& s, const VehicleParams& vehicle,
                                 const NamedGains& gains, F&& f) {
  if (s.kind == ScenarioKind::kMrac) {
    const FirstOrderPlant plant;
    Mrac law(s.scalar_reference, gains);
    return f(plant, law, 0.0, "y");
  }
  const RotorPlant plant{make_plant(vehicle, s).params.motor};
  RotorAsmcOptions o;
  o.nominal = vehicle.motor;
  RotorAsmc law(s.scalar_reference, gains, o);
  const double w0 = s.initial.rotor_speed_rad_s.value_or(s.scalar_reference.at(0.0).value);
  return f(plant, law, w0, "w");
}

}  // namespace quadtune
