// What every quadtune tool shares at its edge: exit codes (DESIGN "Tools and their contract")
// and the wrapper that maps exceptions to them.
#pragma once

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <charconv>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <functional>
#include <string>

#include "quadtune/io/files.hpp"
#include "quadtune/io/input_error.hpp"

namespace quadtune::tools {

inline constexpr int kExitOk = 0;
inline constexpr int kExitInternal = 1;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitInterrupted = 130;

// One signal policy for every tool, for SIGINT (a terminal's Ctrl-C) and SIGTERM (a
// scheduler, `timeout`, `kill`). A tool that keeps a best-so-far result passes a flag: the first
// signal sets it, and the tool stops soon, writes what is complete and exits 130. A second
// signal — or the first, for a tool without a flag — leaves at once with 130, after removing
// every temporary being staged (io/files.hpp), so no half-written file remains.
inline std::atomic<bool>* g_stop_flag = nullptr;

inline void on_stop_signal(int) {
  if (g_stop_flag && !g_stop_flag->exchange(true)) return;
  remove_staged_outputs();
  ::_exit(kExitInterrupted);
}

inline void install_signal_policy(std::atomic<bool>* stop_flag) {
  g_stop_flag = stop_flag;
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
}

// Parses a whole decimal integer (optional '-', then digits) into *out; false for anything
// else, including a value outside long long (no exception, no wrap-around, no saturation).
inline bool parse_integer(const std::string& s, long long* out) {
  if (s.empty() || s.size() > 40) return false;
  const char* first = s.data();
  const char* last = s.data() + s.size();
  if (s[0] == '+') return false;
  const auto [end, ec] = std::from_chars(first, last, *out);
  return ec == std::errc() && end == last;
}

// The one integer check of every tool's command line: a strict integer in [lo, hi] for CLI11,
// with a short message (CLI11's own number checks print DBL_MAX in 309 digits).
inline CLI::Validator integer_in(long long lo, long long hi) {
  const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  return CLI::Validator(
      [lo, hi, range](std::string& s) -> std::string {
        long long v = 0;
        const bool digits = !s.empty() && s.find_first_not_of("0123456789", s[0] == '-' ? 1 : 0) ==
                                              std::string::npos;
        if (!digits) return "expected an integer in " + range + ", got \"" + s.substr(0, 40) + "\"";
        if (!parse_integer(s, &v) || v < lo || v > hi)
          return "expected an integer in " + range + ", got " + s.substr(0, 40) +
                 (s.size() > 40 ? "..." : "");
        return "";
      },
      "INT in " + range);
}

// A finite number in [lo, hi] with a short message.
inline CLI::Validator number_in(double lo, double hi) {
  char buf[80];
  std::snprintf(buf, sizeof buf, "[%g, %g]", lo, hi);
  const std::string range = buf;
  return CLI::Validator(
      [lo, hi, range](std::string& s) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(s.c_str(), &end);
        if (s.empty() || *end != '\0' || !(v >= lo && v <= hi))
          return "expected a number in " + range + ", got \"" + s.substr(0, 40) + "\"";
        return "";
      },
      "NUMBER in " + range);
}

inline constexpr long long kMaxThreads = 1024;

inline constexpr long long kMaxSeed = 9223372036854775807LL;

// Parses argv with `app`, then runs `body`; InputError and CLI errors exit 2 with one message on
// stderr, anything else exits 1; SIGINT exits 130.
inline int run_tool(CLI::App& app, int argc, char** argv, const std::function<int()>& body) {
  install_signal_policy(nullptr);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "%s: %s\n", app.get_name().c_str(), e.what());
    return kExitBadInput;
  }
  try {
    return body();
  } catch (const InputError& e) {
    std::fprintf(stderr, "%s: %s\n", app.get_name().c_str(), e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: internal error: %s\n", app.get_name().c_str(), e.what());
    return kExitInternal;
  }
}

}  // namespace quadtune::tools
