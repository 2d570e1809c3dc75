// Outputs named through symbolic links and special files (AtomicOutputs, io/files.hpp). Staging
// ends in rename(2), which replaces whatever is at its target: run as root, `--out /dev/full`
// once replaced the device node with a regular file, and `--out /dev/stdout` would have replaced
// the link. A link is written through and a device, FIFO or descriptor written in place.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "quadtune/io/files.hpp"
#include "quadtune/io/input_error.hpp"

using namespace quadtune;
using namespace quadtune::testing;
namespace fs = std::filesystem;

namespace {

void expect_no_temporaries(const fs::path& dir) {
  for (const auto& entry : fs::directory_iterator(dir))  // files.cpp names them .qt-*
    CHECK(entry.path().filename().string().rfind(".qt-", 0) != 0);
}

}  // namespace

TEST_CASE("An output named by a symbolic link replaces the link's target and keeps the link",
          "[io]") {
  const ScratchDir scratch("out-link");
  const fs::path& dir = scratch.path();
  fs::create_directory(dir / "data");
  write_text(dir / "data" / "real.json", "old");
  fs::create_symlink("data/real.json", dir / "link.json");  // relative, as `ln -s` makes them
  fs::create_symlink("link.json", dir / "link2.json");      // and a chain of two
  AtomicOutputs out;
  out.add((dir / "link2.json").string(), "new");
  out.commit();
  CHECK(fs::is_symlink(fs::symlink_status(dir / "link2.json")));
  CHECK(fs::is_symlink(fs::symlink_status(dir / "link.json")));
  CHECK(read_text(dir / "data" / "real.json") == "new");
  expect_no_temporaries(dir);
  expect_no_temporaries(dir / "data");
}

TEST_CASE("An output that is a FIFO is written in place, not replaced", "[io]") {
  const ScratchDir scratch("out-fifo");
  const fs::path fifo = scratch.path() / "pipe";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  // A reader first (non-blocking, so that a regression fails the checks instead of hanging).
  const int fd = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK);
  REQUIRE(fd >= 0);
  const std::string content = "{\"schema\": \"quadtune.sim/1\"}\n";
  AtomicOutputs out;
  out.add(fifo.string(), content);
  out.commit();
  char buffer[256] = {};
  const ssize_t n = ::read(fd, buffer, sizeof buffer);
  ::close(fd);
  CHECK(fs::is_fifo(fifo));
  REQUIRE(n == static_cast<ssize_t>(content.size()));
  CHECK(std::string(buffer, static_cast<size_t>(n)) == content);
  expect_no_temporaries(scratch.path());
}

TEST_CASE("An output that cannot take the bytes is an error naming it", "[io]") {
  // /dev/full (Linux): every write fails with ENOSPC. It is a character device, so it is written
  // in place; before, a root user's run replaced it with a regular file and succeeded.
  REQUIRE(fs::is_character_file("/dev/full"));
  AtomicOutputs out;
  out.add("/dev/full", std::string(1 << 16, 'x'));
  CHECK_THROWS_WITH(out.commit(), Catch::Contains("/dev/full: write failed"));
  CHECK(fs::is_character_file("/dev/full"));
}

TEST_CASE("quadtune-sim writes its report through a link to its own standard output",
          "[cli][sim]") {
  // out.json -> /proc/self/fd/1, what /dev/stdout is: the report must come out on the tool's
  // standard output (here the file run_command redirects it to), and the link must stay.
  const ScratchDir scratch("sim-stdout-link");
  const fs::path& dir = scratch.path();
  fs::create_symlink("/proc/self/fd/1", dir / "out.json");
  const CommandResult r = run_command(QUADTUNE_SIM_BINARY, "--out out.json", dir);
  CHECK(r.exit_code == 0);
  CHECK(fs::is_symlink(fs::symlink_status(dir / "out.json")));
  REQUIRE(r.out.find('{') != std::string::npos);
  const auto j = nlohmann::json::parse(r.out.substr(r.out.find('{')));
  CHECK(j["schema"] == "quadtune.sim/1");
  CHECK(j["failed"] == false);
  expect_no_temporaries(dir);
}

TEST_CASE("quadtune-sim exits 2 when a device output refuses the bytes and writes nothing else",
          "[cli][sim]") {
  // --out /dev/full (written in place, after every regular output is staged) fails with ENOSPC:
  // exit 2, one message naming it, and the staged trajectory is not renamed into place.
  REQUIRE(fs::is_character_file("/dev/full"));
  const ScratchDir scratch("sim-dev-full");
  const fs::path& dir = scratch.path();
  const CommandResult r =
      run_command(QUADTUNE_SIM_BINARY, "--out /dev/full --trajectory t.csv", dir);
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("/dev/full: write failed") != std::string::npos);
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  CHECK_FALSE(fs::exists(dir / "t.csv"));
  CHECK(fs::is_character_file("/dev/full"));
  expect_no_temporaries(dir);
}
