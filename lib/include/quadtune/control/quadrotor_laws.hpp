// The one list of quadrotor control laws and their traits. Every dispatcher on the law (which
// class flies for a controller, in which scalar, with which options and gradient Jet) is a fold
// over QuadrotorLaws (registry.hpp); registry.cpp's table reads the names from here.
//
// A law's entry: the controller that flies it, its name in reports, its class template over the
// scalar, the options it is built with (the mission's, with the shared rotor drive merged in)
// and the adaptation gains frozen (set to 0) to linearize it.
#pragma once

#include <array>
#include <cstddef>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <utility>

#include "quadtune/control/adaptive_backstepping.hpp"
#include "quadtune/control/backstepping.hpp"
#include "quadtune/control/cascade_pid.hpp"

namespace quadtune {

enum class ControllerKind { kPid, kBackstepping, kAdaptive };

// What a mission says about its controller; the law-specific options and the rotor drive that
// every quadrotor law shares (merged into the law's options by its entry, nowhere else).
struct ControllerConfig {
  ControllerKind kind = ControllerKind::kPid;
  CascadePidOptions pid;             // PID-specific options (tilt limit, gravity feed-forward)
  BacksteppingOptions backstepping;  // backstepping; also the adaptive controller's outer loops
  RotorDriveOptions drive;           // shared: allocation mode, rotor speed loop gain, ideal rotors
};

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

struct CascadePidLaw {
  static constexpr ControllerKind kController = ControllerKind::kPid;
  static constexpr std::string_view kName = "cascade-pid";
  template <typename T>
  using Class = CascadePidT<T>;
  static CascadePidOptions options(const ControllerConfig& c) { return pid_options(c); }
  static constexpr std::array<std::string_view, 0> kAdaptationGains{};
};

struct BacksteppingLaw {
  static constexpr ControllerKind kController = ControllerKind::kBackstepping;
  static constexpr std::string_view kName = "backstepping";
  template <typename T>
  using Class = BacksteppingT<T>;
  static BacksteppingOptions options(const ControllerConfig& c) { return backstepping_options(c); }
  static constexpr std::array<std::string_view, 0> kAdaptationGains{};
};

struct AdaptiveBacksteppingLaw {
  static constexpr ControllerKind kController = ControllerKind::kAdaptive;
  static constexpr std::string_view kName = "adaptive-backstepping";
  template <typename T>
  using Class = AdaptiveBacksteppingT<T>;
  static BacksteppingOptions options(const ControllerConfig& c) { return backstepping_options(c); }
  static constexpr std::array<std::string_view, 4> kAdaptationGains{"gamma.phi", "gamma.theta",
                                                                    "gamma.psi", "gamma.z"};
};

// The quadrotor laws, in the registry's order.
using QuadrotorLaws = std::tuple<CascadePidLaw, BacksteppingLaw, AdaptiveBacksteppingLaw>;
inline constexpr std::size_t kQuadrotorLawCount = std::tuple_size_v<QuadrotorLaws>;

// f(std::type_identity<Entry>{}) for the entry of `kind` (the last entry for a kind no entry
// has: callers pass only quadrotor controllers).
template <std::size_t I = 0, typename F>
decltype(auto) with_quadrotor_law_entry(ControllerKind kind, F&& f) {
  using Entry = std::tuple_element_t<I, QuadrotorLaws>;
  if constexpr (I + 1 == kQuadrotorLawCount) {
    return f(std::type_identity<Entry>{});
  } else {
    if (kind == Entry::kController) return f(std::type_identity<Entry>{});
    return with_quadrotor_law_entry<I + 1>(kind, std::forward<F>(f));
  }
}

// f(std::type_identity<Entry>{}) for every entry, in order.
template <typename F>
void for_each_quadrotor_law(F&& f) {
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    (f(std::type_identity<std::tuple_element_t<I, QuadrotorLaws>>{}), ...);
  }
  (std::make_index_sequence<kQuadrotorLawCount>{});
}

}  // namespace quadtune
