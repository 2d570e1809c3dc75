// The base of a quadrotor law's entry in the list of laws (quadrotor_laws.hpp): its names, class
// template and showcase scenario as template arguments, no adaptation gains unless the entry
// says otherwise. An entry adds options(config):
//
//   struct CascadePidLaw : QuadrotorLawEntry<CascadePidT, "pid", "cascade-pid", "aerodrome"> {
//     static CascadePidOptions options(const auto& c) { return with_drive(c.pid, c.drive); }
//   };
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <string_view>

namespace quadtune {

// A string literal as a template argument.
template <std::size_t N>
struct LawText {
  char text[N];
  constexpr LawText(const char (&s)[N]) { std::copy_n(s, N, text); }  // NOLINT: implicit
  constexpr std::string_view view() const { return {text, N - 1}; }
};

template <template <typename> class LawClass, LawText Controller, LawText Name, LawText Showcase>
struct QuadrotorLawEntry {
  static constexpr std::string_view kController = Controller.view();  // its --controller name
  static constexpr std::string_view kName = Name.view();              // its name in reports
  template <typename T>
  using Class = LawClass<T>;
  // The gains set to 0 to linearize it with its adaptation frozen.
  static constexpr std::array<std::string_view, 0> kAdaptationGains{};
  // The built-in scenario the benchmarks and the generic tests fly it on.
  static constexpr std::string_view kShowcaseScenario = Showcase.view();
};

}  // namespace quadtune
