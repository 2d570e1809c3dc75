// The one list of quadrotor control laws. Every dispatcher on the law (which class flies for a
// controller, in which scalar, with which options and gradient Jet), the registry's table, the
// controllers' command-line names and help, the benchmarks and the tests' law lists are folds
// over QuadrotorLaws (registry.hpp, registry.cpp).
//
// A law is its own header and source (laws/*.hpp, laws/*.cpp) plus its entry below. The entry is
// a struct beside the law's class (e.g. CascadePidLaw in laws/cascade_pid.hpp):
//   kController        its --controller name ("pid")
//   kName              its name in reports ("cascade-pid")
//   Class<T>           its class template over the scalar (a QuadrotorLawT; law_instances.hpp)
//   options(config)    its options from a mission's ControllerConfig (the rotor drive merged in)
//   kAdaptationGains   the gains set to 0 to linearize it with its adaptation frozen
//   kShowcaseScenario  the scenario the benchmarks and tests fly it on
// Its default gains, bounds and units are the class's default_gains(); it flies the quadrotor
// scenarios and breaks its loops at the LoopPoints of quadrotor_controller.hpp.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <utility>

#include "quadtune/control/laws/adaptive_backstepping.hpp"
#include "quadtune/control/laws/backstepping.hpp"
#include "quadtune/control/laws/cascade_pid.hpp"
#include "quadtune/control/laws/px4.hpp"
#ifdef QUADTUNE_TEST_LAW        // a build with the test-only law of tests/laws/ (CMake option)
#include "laws/cascade_pd.hpp"  // tests/laws/cascade_pd.hpp
#define QUADTUNE_TEST_LAW_ENTRY , CascadePdLaw
#else
#define QUADTUNE_TEST_LAW_ENTRY
#endif

namespace quadtune {

// The quadrotor laws, in the registry's order.
using QuadrotorLaws = std::tuple<CascadePidLaw, BacksteppingLaw, AdaptiveBacksteppingLaw,
                                 Px4Law QUADTUNE_TEST_LAW_ENTRY>;
inline constexpr std::size_t kQuadrotorLawCount = std::tuple_size_v<QuadrotorLaws>;

// A controller is its law's position in QuadrotorLaws. The thesis's three have names for the
// code that picks one; a law added to the list is known by its index or --controller name
// (parse_controller_name, registry.hpp). `adaptive` also flies the single-state examples.
enum class ControllerKind : std::uint8_t { kPid = 0, kBackstepping = 1, kAdaptive = 2 };

template <std::size_t I>
inline constexpr ControllerKind kControllerOf = static_cast<ControllerKind>(I);
static_assert(std::tuple_element_t<0, QuadrotorLaws>::kController == "pid" &&
                  std::tuple_element_t<1, QuadrotorLaws>::kController == "backstepping" &&
                  std::tuple_element_t<2, QuadrotorLaws>::kController == "adaptive",
              "ControllerKind's names are the first three entries of QuadrotorLaws");

// What a mission says about its controller; the law-specific options and the rotor drive that
// every quadrotor law shares (merged into the law's options by its entry, nowhere else).
struct ControllerConfig {
  ControllerKind kind = ControllerKind::kPid;
  CascadePidOptions pid;             // PID-specific options (tilt limit, gravity feed-forward)
  BacksteppingOptions backstepping;  // backstepping; also the adaptive controller's outer loops
  RotorDriveOptions drive;           // shared: allocation mode, rotor speed loop gain, ideal rotors
};

// f(std::type_identity<Entry>{}) for the entry of `kind` (the last entry for a kind no entry
// has: callers pass only quadrotor controllers).
template <std::size_t I = 0, typename F>
decltype(auto) with_quadrotor_law_entry(ControllerKind kind, F&& f) {
  using Entry = std::tuple_element_t<I, QuadrotorLaws>;
  if constexpr (I + 1 == kQuadrotorLawCount) {
    return f(std::type_identity<Entry>{});
  } else {
    if (kind == kControllerOf<I>) return f(std::type_identity<Entry>{});
    return with_quadrotor_law_entry<I + 1>(kind, std::forward<F>(f));
  }
}

// f(std::type_identity<Entry>{}, kind) for every entry, in order.
template <typename F>
void for_each_quadrotor_law(F&& f) {
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    (f(std::type_identity<std::tuple_element_t<I, QuadrotorLaws>>{}, kControllerOf<I>), ...);
  }
  (std::make_index_sequence<kQuadrotorLawCount>{});
}

}  // namespace quadtune
