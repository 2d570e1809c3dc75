// Reading input files and writing output files atomically (temporary file, then rename), so a
// failed or interrupted run never leaves a half-written output.
#pragma once

#include <cstddef>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

namespace quadtune {

// Nesting deeper than this is refused (no config or report nests beyond 8).
inline constexpr int kMaxJsonDepth = 64;

// The largest input file a tool reads (a config, report or trajectory CSV): a 50 s flight
// logged at every 0.001 s step is about 20 MiB of CSV; the cap keeps a tool's memory bounded
// whatever path it is given (/dev/zero, a FIFO).
inline constexpr std::size_t kMaxInputBytes = std::size_t{64} << 20;

// The whole of an input file, at most kMaxInputBytes; InputError names the file when it is
// missing, a directory, unreadable or larger than the cap.
std::string read_input_file(const std::string& path);

// Parses a JSON file strictly; InputError names the file (and line/column or JSON path) when it
// is missing, a directory, malformed, nested deeper than kMaxJsonDepth, or repeats a key in
// one object (JSON leaves that undefined; a last-wins reader would hide the first value).
nlohmann::json read_json_file(const std::string& path);
// The same for JSON text that did not come from a file (a Python dict, ...): `name` stands for
// the file in messages.
nlohmann::json parse_json_text(const std::string& text, const std::string& name);
nlohmann::ordered_json parse_ordered_json_text(const std::string& text, const std::string& name);
// The same, keeping the order of object keys (the report tool shows gains in file order).
nlohmann::ordered_json read_ordered_json_file(const std::string& path);

// Removes every temporary that is being staged right now. Async-signal-safe: the tools' SIGINT
// and SIGTERM handlers call it before _exit, so an interrupt never leaves a temporary behind.
void remove_staged_outputs() noexcept;
// Other temporaries (e.g. the report's gnuplot scripts) join the same table: track before
// creating the file, untrack after removing it. -1: not tracked (table full or path too long).
int track_temporary(const std::string& path);
void untrack_temporary(int slot);

// InputError when an output at `path` could not be staged: its directory does not exist or
// cannot be written (a device or descriptor is not checked). Tools ask before long work.
void check_output_directory(const std::string& path);

// Writes `content` to `path` via a temporary in the same directory and rename(2) (as
// AtomicOutputs does for one file). Throws InputError when the path cannot be written.
void write_file_atomic(const std::string& path, const std::string& content);

// A directory of outputs (a report: `files` are name and content) that appears whole or not at
// all: staged as a new directory beside `dir`, then renamed into place when `dir` is missing or
// empty, or swapped with it in one step (RENAME_EXCHANGE) when it holds only a report's files
// (index.html, report.md, *.svg). A `dir` holding other files too gets the report's files
// renamed into it one by one. No staging directory remains after an error or a signal.
void write_directory_atomic(const std::string& dir,
                            const std::vector<std::pair<std::string, std::string>>& files);

// Several outputs that appear together or not at all: every file is staged to its temporary
// first, and only when all are staged are they renamed into place. Temporaries left by a
// failure are removed. add() refuses a path named twice (e.g. --out and --trajectory the same
// file) and a directory, before anything is written. A symbolic link is written through (its
// target replaced, the link kept); a device, FIFO or descriptor (/dev/null, /dev/stdout) cannot
// be staged and is written in place, after every regular file is staged.
class AtomicOutputs {
 public:
  void add(const std::string& path, const std::string& content);
  // An output written as the run goes (a streamed trajectory): its temporary is opened now and
  // renamed with the others by commit(); the stream lives until then. Same checks as add().
  std::ostream& stream(const std::string& path);
  void commit();  // throws InputError; nothing is renamed unless every file was staged
  // What add() and stream() check, for a tool to ask before its long work: InputError when
  // `path` clashes with an output already named, is a directory, or lies in a directory that
  // does not exist or cannot be written.
  void check(const std::string& path) const;
  ~AtomicOutputs();

 private:
  struct Staged {
    std::string path, target, tmp;  // as given, the file it replaces, the temporary
    int slot = -1;                  // in the table remove_staged_outputs() reads
  };
  struct Streamed {
    Staged file;  // tmp empty: written in place (a device or descriptor)
    std::unique_ptr<std::ofstream> out;
  };
  std::vector<std::pair<std::string, std::string>> pending_;
  std::vector<Streamed> streams_;
  std::vector<Staged> staged_;
};

}  // namespace quadtune
