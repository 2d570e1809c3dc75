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
#include <utility>
#include <vector>

#include "quadtune/autodiff.hpp"
#include "quadtune/control/mrac.hpp"
#include "quadtune/control/named_gains.hpp"
#include "quadtune/control/quadrotor_laws.hpp"
#include "quadtune/control/rotor_asmc.hpp"
#include "quadtune/model/scalar_plants.hpp"
#include "quadtune/reference/scenario.hpp"
#include "quadtune/simd/lane_math.hpp"

namespace quadtune {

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
  std::string_view showcase_scenario;  // the built-in scenario benchmarks and tests fly it on
  // Its default gains carried to another vehicle (nullptr: the same for every vehicle).
  NamedGains (*gains_for_vehicle)(NamedGains, const VehicleParams&) = nullptr;
  // The gain that is its commanded tilt limit [deg], if it has one (empty: none).
  std::string_view tilt_limit_gain;
  // The optimizer a tuning of it takes when none is named (empty: the tuner's own choice).
  std::string_view default_optimizer;
};

// Every law, in a fixed order: the quadrotor laws of QuadrotorLaws (cascade-pid, backstepping,
// adaptive-backstepping, ...), then mrac and rotor-asmc.
const std::vector<LawEntry>& laws();
// The quadrotor laws alone (the entries of QuadrotorLaws), in the same order.
std::vector<const LawEntry*> quadrotor_laws();

// The law that `kind` flies on scenarios of `scenario` kind (the one resolution of "adaptive").
// For a controller that does not fly them (controller_flies is false; the tools refuse it),
// the scenario's own law.
const LawEntry& law_of(ControllerKind kind, ScenarioKind scenario);
bool controller_flies(ControllerKind kind, const Scenario& s);

// The controllers and their command-line names, one per entry of QuadrotorLaws: pid,
// backstepping, adaptive, ...
const std::vector<ControllerKind>& controller_kinds();
std::string_view controller_name(ControllerKind k);
bool parse_controller_name(std::string_view name, ControllerKind* out);  // false if unknown
std::string controller_names_help();  // "pid, backstepping or adaptive"

// The controller a scenario flies when none is named: the single-state examples fly their
// own adaptive law, quadrotor scenarios the cascade PID.
ControllerKind default_controller(ScenarioKind scenario);

// Builds the quadrotor law of `c` (its options with c.drive merged in) for `reference` with
// `gains`, and returns f(law). The one place where the concrete class of a law is chosen.
template <typename F>
decltype(auto) with_quadrotor_law(const ControllerConfig& c, const VehicleParams& nominal,
                                  const QuadReference& reference, const NamedGains& gains, F&& f) {
  return with_quadrotor_law_entry(c.kind, [&]<typename Entry>(std::type_identity<Entry>) {
    typename Entry::template Class<double> law(nominal, reference, gains, Entry::options(c));
    return f(law);
  });
}

// Whether T is a quadrotor law's own gradient Jet (GradientJet<Law>, sized for its gains). A law
// has instances in double, the ensemble lanes, ClosedLoopJet and FewGainsJet, and in its own
// gradient Jet only (its .cpp's explicit instances).
template <typename T>
inline constexpr bool kIsGradientJet = []<std::size_t... I>(std::index_sequence<I...>) {
  return (std::is_same_v<T, GradientJet<std::tuple_element_t<I, QuadrotorLaws>::template Class>> ||
          ...);
}
(std::make_index_sequence<kQuadrotorLawCount>{});
template <typename Entry, typename T>
inline constexpr bool kLawBuiltFor =
    !kIsGradientJet<T> || std::is_same_v<T, GradientJet<Entry::template Class>>;
static_assert(!kIsGradientJet<FewGainsJet>, "FewGainsJet must not be a law's own gradient Jet");

// The first entry of QuadrotorLaws with an instance in T.
template <typename T, std::size_t I = 0>
auto first_law_built_for_impl() {
  using Entry = std::tuple_element_t<I, QuadrotorLaws>;
  if constexpr (kLawBuiltFor<Entry, T> || I + 1 == kQuadrotorLawCount)
    return std::type_identity<Entry>{};
  else
    return first_law_built_for_impl<T, I + 1>();
}
template <typename T>
using first_law_built_for = typename decltype(first_law_built_for_impl<T>())::type;

// The same for any scalar T: `gains` are the law's gains in its default_gains() order (all of
// them), as T — with T = GradientJet<Law> they carry the derivative directions of a gradient.
// Throws std::invalid_argument for a gradient Jet that is another law's.
template <typename T, typename F>
decltype(auto) with_quadrotor_law(const ControllerConfig& c, const VehicleParams& nominal,
                                  const QuadReference& reference, std::span<const T> gains, F&& f) {
  auto build = [&]<typename Entry>(std::type_identity<Entry>) -> decltype(auto) {
    using Law = typename Entry::template Class<T>;
    if (gains.size() != static_cast<std::size_t>(Law::kGains))
      throw std::invalid_argument("with_quadrotor_law: wrong gain count");
    std::array<T, Law::kGains> a;
    std::copy_n(gains.begin(), Law::kGains, a.begin());
    Law law(nominal, reference, a, Entry::options(c));
    return f(law);
  };
  // The type f returns, from a law that has an instance in T.
  using R = decltype(build(std::type_identity<first_law_built_for<T>>{}));
  return with_quadrotor_law_entry(c.kind, [&]<typename Entry>(std::type_identity<Entry> e) -> R {
    if constexpr (kLawBuiltFor<Entry, T>)
      return build(e);
    else
      throw std::invalid_argument("with_quadrotor_law: a gradient Jet sized for another law");
  });
}

// Calls f(std::type_identity<J>{}) with J = GradientJet<Law> for the quadrotor law of `kind`:
// the Jet its gains' gradient is flown in (autodiff.hpp).
template <typename F>
decltype(auto) with_gradient_jet(ControllerKind kind, F&& f) {
  return with_quadrotor_law_entry(kind, [&]<typename Entry>(std::type_identity<Entry>) {
    return f(std::type_identity<GradientJet<Entry::template Class>>{});
  });
}

// The same for a gradient with respect to `free_gains` of the law's gains: FewGainsJet when
// they fit in it, otherwise the law's GradientJet.
template <typename F>
decltype(auto) with_gradient_jet(ControllerKind kind, std::size_t free_gains, F&& f) {
  if (free_gains <= static_cast<std::size_t>(FewGainsJet::DIMENSION))
    return f(std::type_identity<FewGainsJet>{});
  return with_gradient_jet(kind, std::forward<F>(f));
}

// Builds the ensemble instance (plants in SIMD lanes, sim/ensemble_flight.hpp) of c's law with
// lane i's gains from lane_gains[i] (1 … kLaneWidth sets; the lanes beyond repeat the last) and
// returns f(law). Every quadrotor law has one; a lane's gains enter it as the NamedGains
// constructor's would, so equal sets in every lane fly as that constructor's law.
template <typename F>
decltype(auto) with_ensemble_law(const ControllerConfig& c, const VehicleParams& nominal,
                                 const QuadReference& reference,
                                 std::span<const NamedGains* const> lane_gains, F&& f) {
  if (lane_gains.empty() || lane_gains.size() > static_cast<std::size_t>(kLaneWidth))
    throw std::invalid_argument("with_ensemble_law: 1 to kLaneWidth gain sets");
  return with_quadrotor_law_entry(c.kind, [&]<typename Entry>(std::type_identity<Entry>) {
    using Law = typename Entry::template Class<EnsembleScalar>;
    const NamedGains defaults = Law::default_gains();
    std::array<EnsembleScalar, Law::kGains> a;
    for (std::size_t k = 0; k < static_cast<std::size_t>(Law::kGains); ++k) {
      const std::string& name = defaults.specs()[k].name;
      for (int i = 0; i < kLaneWidth; ++i)
        a[k].set(
            i, lane_gains[std::min(static_cast<std::size_t>(i), lane_gains.size() - 1)]->get(name));
    }
    Law law(nominal, reference, a, Entry::options(c));
    return f(law);
  });
}

// The same with `gains` in every lane.
template <typename F>
decltype(auto) with_ensemble_law(const ControllerConfig& c, const VehicleParams& nominal,
                                 const QuadReference& reference, const NamedGains& gains, F&& f) {
  const NamedGains* one[1] = {&gains};
  return with_ensemble_law(c, nominal, reference, std::span<const NamedGains* const>(one),
                           std::forward<F>(f));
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
