#include "quadtune/io/files.hpp"

#include <fcntl.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "quadtune/io/input_error.hpp"

namespace quadtune {

namespace {

// The temporaries being staged, for remove_staged_outputs() in a signal handler: fixed
// storage, no allocation, plain loads and stores of lock-free atomics.
constexpr int kMaxStaged = 256;
constexpr size_t kMaxStagedPath = 4096;
char g_staged[kMaxStaged][kMaxStagedPath];
std::atomic<bool> g_staged_used[kMaxStaged];
std::atomic<bool> g_staged_is_dir[kMaxStaged];  // a staging directory: its files, then itself
std::atomic<unsigned> g_stage_counter{0};

}  // namespace

namespace {

int track(const std::string& tmp, bool is_dir) {
  if (tmp.size() >= kMaxStagedPath) return -1;
  for (int i = 0; i < kMaxStaged; ++i) {
    if (g_staged_used[i].load()) continue;
    std::memcpy(g_staged[i], tmp.c_str(), tmp.size() + 1);
    g_staged_is_dir[i].store(is_dir);
    g_staged_used[i].store(true);
    return i;
  }
  return -1;
}

// Removes the files of a flat directory, then the directory, with system calls only
// (async-signal-safe: no opendir, whose stream is allocated).
void remove_flat_directory(const char* dir) noexcept {
  const int fd = ::open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd >= 0) {
    alignas(8) static char buffer[8192];  // only the signal handler and one thread use it
    for (;;) {
      const long n = ::syscall(SYS_getdents64, fd, buffer, sizeof buffer);
      if (n <= 0) break;
      for (long at = 0; at < n;) {
        struct Entry {
          std::uint64_t ino;
          std::int64_t off;
          unsigned short reclen;
          unsigned char type;
          char name[1];
        };
        const auto* e = reinterpret_cast<const Entry*>(buffer + at);
        const bool dot =
            e->name[0] == '.' && (e->name[1] == '\0' || (e->name[1] == '.' && e->name[2] == '\0'));
        if (!dot) ::unlinkat(fd, e->name, 0);
        at += e->reclen;
      }
    }
    ::close(fd);
  }
  ::rmdir(dir);
}

}  // namespace

int track_temporary(const std::string& tmp) {
  return track(tmp, false);
}

void untrack_temporary(int slot) {
  if (slot >= 0) g_staged_used[slot].store(false);
}

namespace {

// A short temporary name in the output's own directory (rename(2) stays atomic, and a valid
// 255-byte output name does not become an over-long temporary name).
std::string temporary_for(const std::string& path) {
  const std::filesystem::path p(path);
  const std::string name = ".qt-" + std::to_string(::getpid()) + "-" +
                           std::to_string(g_stage_counter.fetch_add(1)) + ".tmp";
  return (p.parent_path() / name).string();
}

// Where an output's bytes go. rename(2) replaces whatever sits at its target, so staging is for
// regular files only: a symbolic link is followed hop by hop and its final target replaced (the
// link stays, as a shell's `>` would write through it); a path that names something else (a
// device such as /dev/null, a FIFO) or whose links pass through /proc (/dev/stdout, /dev/fd/N:
// an open descriptor of this process, perhaps a file opened for appending) is written in place
// (write_whole: a device or descriptor has nothing to stage).
struct OutputTarget {
  std::string path;  // the file to replace, or to write in place
  bool in_place = false;
};

OutputTarget output_target(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path p = fs::absolute(path, ec);
  if (ec) return {path, false};
  constexpr int kMaxHops = 40;  // as the kernel's own limit on a chain of links
  for (int hop = 0; hop <= kMaxHops; ++hop) {
    const fs::path dir = fs::weakly_canonical(p.parent_path(), ec);
    if (ec) return {path, false};  // staging reports the unusable directory
    const std::string d = dir.string();
    if (d == "/proc" || d.rfind("/proc/", 0) == 0) return {path, true};
    p = dir / p.filename();
    const fs::file_status link = fs::symlink_status(p, ec);
    if (ec || !fs::exists(link)) return {p.string(), false};  // a new file
    if (fs::is_regular_file(link)) return {p.string(), false};
    if (!fs::is_symlink(link)) return {path, true};  // a device, FIFO or socket
    const fs::path next = fs::read_symlink(p, ec);
    if (ec) return {path, true};
    p = next.is_absolute() ? next : dir / next;
  }
  return {path, true};  // a loop of links: opening it reports the error
}

// Writes the whole of `content` to `file`; errors name `shown`, the path the user gave.
void write_whole(const std::string& file, const std::string& shown, const std::string& content) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  if (!out) throw InputError(shown + ": cannot open for writing");
  out << content;
  out.flush();
  if (!out) throw InputError(shown + ": write failed (disk full?)");
}

// Stages `content` for `target` (messages name `path`, the name the user gave).
std::string stage(const std::string& path, const std::string& target, const std::string& content,
                  int* slot) {
  const std::string tmp = temporary_for(target);
  *slot = track_temporary(tmp);
  try {
    write_whole(tmp, path, content);
  } catch (...) {
    std::remove(tmp.c_str());  // nothing there if it could not be opened
    untrack_temporary(*slot);
    throw;
  }
  return tmp;
}

}  // namespace

void check_output_directory(const std::string& path) {
  const OutputTarget target = output_target(path);
  if (target.in_place) return;  // a device or descriptor: opened when written
  std::filesystem::path dir = std::filesystem::path(target.path).parent_path();
  if (dir.empty()) dir = ".";
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec))
    throw InputError(path + ": its directory " + dir.string() + " does not exist");
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    throw InputError(path + ": its directory " + dir.string() + " cannot be written");
}

void remove_staged_outputs() noexcept {
  for (int i = 0; i < kMaxStaged; ++i)
    if (g_staged_used[i].load()) {
      if (g_staged_is_dir[i].load())
        remove_flat_directory(g_staged[i]);
      else
        ::unlink(g_staged[i]);
    }
}

void write_file_atomic(const std::string& path, const std::string& content) {
  AtomicOutputs out;
  out.add(path, content);
  out.commit();
}

void AtomicOutputs::check(const std::string& path) const {
  std::error_code ec;
  // The file each name will write: links followed hop by hop, a dangling one too (its target
  // is the file that would be created), so two names of one file are caught.
  auto resolved = [](const std::string& p) {
    std::error_code e;
    return std::filesystem::weakly_canonical(std::filesystem::absolute(output_target(p).path, e),
                                             e);
  };
  const std::filesystem::path key = resolved(path);
  auto clash = [&](const std::string& other) { return resolved(other) == key || other == path; };
  bool twice = false;
  for (const auto& [other, unused] : pending_) twice = twice || clash(other);
  for (const Streamed& s : streams_) twice = twice || clash(s.file.path);
  if (twice)
    throw InputError(path +
                     ": named twice as an output (two outputs would overwrite each "
                     "other; give them different names)");
  if (std::filesystem::is_directory(path, ec))
    throw InputError(path + ": is a directory, not an output file");
  check_output_directory(path);
}

void AtomicOutputs::add(const std::string& path, const std::string& content) {
  check(path);
  pending_.push_back({path, content});
}

std::ostream& AtomicOutputs::stream(const std::string& path) {
  check(path);
  const OutputTarget target = output_target(path);
  Streamed s;
  s.file.path = path;
  s.file.target = target.path;
  if (!target.in_place) {
    s.file.tmp = temporary_for(target.path);
    s.file.slot = track_temporary(s.file.tmp);
  }
  s.out = std::make_unique<std::ofstream>(target.in_place ? target.path : s.file.tmp,
                                          std::ios::binary | std::ios::trunc);
  if (!*s.out) {
    if (!s.file.tmp.empty()) std::remove(s.file.tmp.c_str());
    untrack_temporary(s.file.slot);
    throw InputError(path + ": cannot open for writing");
  }
  streams_.push_back(std::move(s));
  return *streams_.back().out;
}

void AtomicOutputs::commit() {
  // The streamed files are complete: close them and stage them with the rest.
  for (Streamed& s : streams_) {
    s.out->flush();
    s.out->close();
    if (s.out->fail()) throw InputError(s.file.path + ": write failed (disk full?)");
    if (!s.file.tmp.empty()) staged_.push_back(s.file);
    s.file.tmp.clear();  // now the staged list's to remove
  }
  streams_.clear();
  std::vector<std::pair<std::string, const std::string*>> in_place;
  for (const auto& [path, content] : pending_) {
    const OutputTarget target = output_target(path);
    if (target.in_place) {
      in_place.emplace_back(target.path, &content);
      continue;
    }
    int slot = -1;
    const std::string tmp = stage(path, target.path, content, &slot);
    staged_.push_back({path, target.path, tmp, slot});
  }
  // Every file is staged: now the outputs that cannot be staged, then the renames.
  for (const auto& [path, content] : in_place) write_whole(path, path, *content);
  for (const Staged& s : staged_) {
    if (std::rename(s.tmp.c_str(), s.target.c_str()) != 0)
      throw InputError(s.path + ": cannot rename the staged file into place");
    untrack_temporary(s.slot);
  }
  staged_.clear();
  pending_.clear();
}

AtomicOutputs::~AtomicOutputs() {
  for (Streamed& s : streams_) {
    s.out.reset();
    if (!s.file.tmp.empty()) std::remove(s.file.tmp.c_str());
    untrack_temporary(s.file.slot);
  }
  for (const Staged& s : staged_) {
    std::remove(s.tmp.c_str());
    untrack_temporary(s.slot);
  }
}

namespace {

// Whether every entry of `dir` is a regular file a report writes (so that the whole directory
// may be swapped for the new one): index.html, report.md, *.svg.
bool holds_only_report_files(const std::filesystem::path& dir) {
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    const bool ours = name == "index.html" || name == "report.md" ||
                      (name.size() > 4 && name.compare(name.size() - 4, 4, ".svg") == 0);
    if (!ours || !e.is_regular_file(ec)) return false;
  }
  return !ec;
}

}  // namespace

void write_directory_atomic(const std::string& dir,
                            const std::vector<std::pair<std::string, std::string>>& files) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path target = fs::absolute(dir, ec);
  if (ec) throw InputError(dir + ": not a usable path");
  const bool exists = fs::exists(fs::symlink_status(target, ec));
  if (exists && !fs::is_directory(target, ec))
    throw InputError(dir + ": exists and is not a directory");
  for (const auto& [name, content] : files)
    if (name.empty() || name.size() > 255 || name.find('/') != std::string::npos)
      throw InputError(dir + ": " + quoted_input(name) + " is not a file name");
  fs::path parent = target.parent_path();
  if (!fs::is_directory(parent, ec))
    throw InputError(dir + ": its directory " + parent.string() + " does not exist");
  if (::access(parent.c_str(), W_OK | X_OK) != 0)
    throw InputError(dir + ": its directory " + parent.string() + " cannot be written");
  // Stage the whole directory beside its target (the same file system: rename is atomic).
  const fs::path staging = parent / (".qt-" + std::to_string(::getpid()) + "-" +
                                     std::to_string(g_stage_counter.fetch_add(1)) + ".tmpdir");
  const int slot = track(staging.string(), true);
  struct Cleanup {
    const fs::path& path;
    int slot;
    bool armed = true;
    ~Cleanup() {
      if (!armed) return;
      std::error_code e;
      fs::remove_all(path, e);
      untrack_temporary(slot);
    }
  } cleanup{staging, slot};
  if (!fs::create_directory(staging, ec))
    throw InputError(dir + ": cannot create a staging directory in " + parent.string());
  for (const auto& [name, content] : files)
    write_whole((staging / name).string(), dir + "/" + name, content);
  const bool empty = exists && fs::is_empty(target, ec);
  if (!exists || empty) {
    // rename(2) moves a directory over a missing or empty one in one step.
    if (::rename(staging.c_str(), target.c_str()) != 0)
      throw InputError(dir + ": cannot move the staged report into place");
    cleanup.armed = false;
    untrack_temporary(slot);
    return;
  }
  if (holds_only_report_files(target) &&
      ::syscall(SYS_renameat2, AT_FDCWD, staging.c_str(), AT_FDCWD, target.c_str(),
                2 /* RENAME_EXCHANGE */) == 0)
    return;  // the old report is now at `staging`, which the cleanup removes
  // A directory holding other files too: the report's files replace theirs one by one.
  for (const auto& [name, content] : files)
    if (::rename((staging / name).c_str(), (target / name).c_str()) != 0)
      throw InputError(dir + "/" + name + ": cannot rename the staged file into place");
}

}  // namespace quadtune
