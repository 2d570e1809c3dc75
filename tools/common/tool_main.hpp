// What every quadtune tool shares at its edge: exit codes (DESIGN "Tools and their contract")
// and the wrapper that maps exceptions to them.
#pragma once

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>
#include <exception>
#include <functional>

#include "quadtune/io/input_error.hpp"

namespace quadtune::tools {

inline constexpr int kExitOk = 0;
inline constexpr int kExitInternal = 1;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitInterrupted = 130;

// SIGINT before anything is finished: leave at once with 130. Outputs are staged and renamed
// only at the end (io/files.hpp), so no half-written file appears. (Long-running tools that
// keep a best-so-far result install their own handler.)
inline void exit_on_interrupt(int) {
  ::_exit(kExitInterrupted);
}

// Parses argv with `app`, then runs `body`; InputError and CLI errors exit 2 with one message on
// stderr, anything else exits 1; SIGINT exits 130.
inline int run_tool(CLI::App& app, int argc, char** argv, const std::function<int()>& body) {
  std::signal(SIGINT, exit_on_interrupt);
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
