// The processes of an MPI job. `mpirun -np N quadtune-bench ...` spreads each block
// of a batch comparison over the ranks and gathers it on rank 0; `mpirun -np N quadtune-tune ...`
// runs the optimizer on rank 0 and spreads every evaluation's flights over the ranks (OpenMP
// threads inside each). Rank 0 alone speaks and writes. Without MPI (QUADTUNE_MPI off) or
// started without a launcher there is one rank and nothing changes. Open MPI is the engine:
// nothing here distributes work by hand.
#pragma once

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

#include "quadtune/tune/comparison.hpp"
#include "quadtune/tune/flight_exchange.hpp"

#ifdef QUADTUNE_MPI
#include <mpi.h>
#endif

namespace quadtune::tools {

class Ranks {
 public:
  static constexpr long kMaxGatherBytes = 2147483647L;

  // MPI starts only under a launcher (mpirun, srun: it sets the rank variables); a plain start
  // is one rank without MPI, as fast as a build without it. The other ranks' stderr is closed
  // (every rank parses the same command line and would say the same); fail() still speaks.
  Ranks(int* argc, char*** argv) {
#ifdef QUADTUNE_MPI
    launched_ =
        std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMI_SIZE") || std::getenv("PMIX_RANK");
    if (!launched_) return;
    int provided = 0;
    MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);  // OpenMP inside, MPI on main
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
    if (rank_ != 0) {
      stderr_fd_ = dup(2);
      if (!std::freopen("/dev/null", "w", stderr)) std::_Exit(1);
    }
#else
    (void)argc;
    (void)argv;
#endif
  }
  ~Ranks() {
#ifdef QUADTUNE_MPI
    if (launched_) MPI_Finalize();
#endif
  }
  Ranks(const Ranks&) = delete;
  Ranks& operator=(const Ranks&) = delete;

  int rank() const {
    return rank_;
  }
  int size() const {
    return size_;
  }
  bool root() const {
    return rank_ == 0;
  }

  // Returns on every rank once all have called it: after it, what each did before it (say,
  // install its signal handlers) is done on every rank.
  void synchronize() const {
#ifdef QUADTUNE_MPI
    if (size_ > 1) MPI_Barrier(MPI_COMM_WORLD);
#endif
  }

  // True on every rank when `mine` is true on any (all ranks must call it).
  bool any(bool mine) const {
#ifdef QUADTUNE_MPI
    if (size_ > 1) {
      int in = mine ? 1 : 0, out = 0;
      MPI_Allreduce(&in, &out, 1, MPI_INT, MPI_LOR, MPI_COMM_WORLD);
      return out != 0;
    }
#endif
    return mine;
  }

  // Rank 0's v on every rank.
  template <class T>
  void broadcast(std::vector<T>& v) const {
    static_assert(std::is_trivially_copyable_v<T>);
#ifdef QUADTUNE_MPI
    if (size_ == 1) return;
    unsigned long n = v.size();
    MPI_Bcast(&n, 1, MPI_UNSIGNED_LONG, 0, MPI_COMM_WORLD);
    v.resize(n);
    MPI_Bcast(v.data(), static_cast<int>(n * sizeof(T)), MPI_BYTE, 0, MPI_COMM_WORLD);
#else
    (void)v;
#endif
  }

  // Every rank's part on rank 0, in rank order (plain values as bytes: every rank runs this
  // same binary); the other ranks get an empty list.
  template <class T>
  std::vector<std::vector<T>> gather(const std::vector<T>& part) const {
    static_assert(std::is_trivially_copyable_v<T>);
    std::vector<std::vector<T>> parts;
#ifdef QUADTUNE_MPI
    if (size_ > 1) {
      // MPI counts are int: a part (and their sum) must stay under 2 GiB.
      if (part.size() * sizeof(T) > static_cast<size_t>(kMaxGatherBytes))
        fail("quadtune", "a part of more than 2 GiB to gather", 1);
      const int bytes = static_cast<int>(part.size() * sizeof(T));
      std::vector<int> counts(static_cast<size_t>(size_)), offsets(static_cast<size_t>(size_));
      MPI_Gather(&bytes, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
      long all = 0;
      for (int r = 0; r < size_; ++r) offsets[r] = static_cast<int>(all), all += counts[r];
      if (all > kMaxGatherBytes) fail("quadtune", "more than 2 GiB to gather on rank 0", 1);
      std::vector<char> buffer(root() ? static_cast<size_t>(all) : 0);
      MPI_Gatherv(part.data(), bytes, MPI_BYTE, buffer.data(), counts.data(), offsets.data(),
                  MPI_BYTE, 0, MPI_COMM_WORLD);
      if (!root()) return parts;
      for (int r = 0; r < size_; ++r) {
        std::vector<T> p(static_cast<size_t>(counts[r]) / sizeof(T));
        std::memcpy(p.data(), buffer.data() + offsets[r], static_cast<size_t>(counts[r]));
        parts.push_back(std::move(p));
      }
      return parts;
    }
#endif
    parts.push_back(part);
    return parts;
  }

  // Ends every rank of the job at once with `code`, after one message (a rank that cannot go
  // on: the others would wait for it forever).
  [[noreturn]] void fail(const std::string& tool, const std::string& why, int code) const {
    const std::string line = tool + ": rank " + std::to_string(rank_) + ": " + why + "\n";
    const int fd = stderr_fd_ >= 0 ? stderr_fd_ : 2;
    if (write(fd, line.data(), line.size()) < 0) {
    }
#ifdef QUADTUNE_MPI
    if (size_ > 1) MPI_Abort(MPI_COMM_WORLD, code);
#endif
    std::_Exit(code);
  }

 private:
  int rank_ = 0, size_ = 1;
  bool launched_ = false;
  int stderr_fd_ = -1;
};

// The comparison's blocks over the ranks: each rank's flown runs to rank 0, and the interrupt
// shared so that every rank stops after the same block.
inline BatchProcesses comparison_processes(const Ranks& ranks) {
  BatchProcesses p;
  p.rank = ranks.rank();
  p.size = ranks.size();
  if (ranks.size() == 1) return p;
  p.exchange = [&ranks](std::vector<ComparisonRun>& runs, std::vector<char>& done, bool stop) {
    std::vector<unsigned long> index;
    std::vector<ComparisonRun> flown;
    for (size_t k = 0; k < done.size(); ++k)
      if (done[k]) index.push_back(k), flown.push_back(runs[k]);
    const auto indices = ranks.gather(index);
    const auto parts = ranks.gather(flown);
    for (size_t r = 1; r < parts.size(); ++r)
      for (size_t i = 0; i < parts[r].size(); ++i) {
        runs[indices[r][i]] = parts[r][i];
        done[indices[r][i]] = 1;
      }
    return ranks.any(stop);
  };
  return p;
}

// A tuning problem's flights over the ranks (GainProblem::distribute).
class RankFlightExchange : public FlightExchange {
 public:
  explicit RankFlightExchange(const Ranks& ranks) : ranks_(ranks) {}
  int rank() const override { return ranks_.rank(); }
  int size() const override { return ranks_.size(); }
  void broadcast(std::vector<double>& job) override { ranks_.broadcast(job); }
  std::vector<std::vector<double>> gather(const std::vector<double>& part) override {
    return ranks_.gather(part);
  }

 private:
  const Ranks& ranks_;
};

}  // namespace quadtune::tools
