// The processes of an MPI job (issue 13): `mpirun -np N quadtune-bench ...` spreads the flights
// of a batch comparison over the ranks (OpenMP threads inside each) and gathers them on rank 0,
// which alone writes. Without MPI (QUADTUNE_MPI off) or launched alone, there is one rank and
// nothing changes. Open MPI is the engine; nothing here distributes work by hand.
#pragma once

#include <cstdlib>
#include <cstring>
#include <vector>

#include "quadtune/tune/comparison.hpp"

#ifdef QUADTUNE_MPI
#include <mpi.h>
#endif

namespace quadtune::tools {

class Ranks {
 public:
  // MPI starts only under a launcher (mpirun, srun: it sets the rank variables); a plain start
  // is one rank without MPI, as fast as a build without it.
  Ranks(int* argc, char*** argv) {
#ifdef QUADTUNE_MPI
    launched_ =
        std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMI_SIZE") || std::getenv("PMIX_RANK");
    if (!launched_) return;
    int provided = 0;
    MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);  // OpenMP inside, MPI on main
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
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

  // The flights of `total` this rank flies: k with k mod size = rank (interleaved, so that
  // every rank gets every entry and scenario: balanced when scenarios differ in length).
  std::vector<size_t> share(size_t total) const {
    std::vector<size_t> mine;
    for (size_t k = static_cast<size_t>(rank_); k < total; k += static_cast<size_t>(size_))
      mine.push_back(k);
    return mine;
  }

  // Collects every rank's flown runs into rank 0's runs and done (the others keep theirs).
  void gather(std::vector<ComparisonRun>& runs, std::vector<char>& done) const {
#ifdef QUADTUNE_MPI
    if (size_ == 1) return;
    std::vector<unsigned long> index;
    std::vector<ComparisonRun> flown;
    for (size_t k = 0; k < done.size(); ++k)
      if (done[k]) index.push_back(k), flown.push_back(runs[k]);
    int count = static_cast<int>(index.size());
    std::vector<int> counts(static_cast<size_t>(size_)), offsets(static_cast<size_t>(size_));
    MPI_Gather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
    int all = 0;
    for (int r = 0; r < size_; ++r) offsets[r] = all, all += counts[r];
    std::vector<unsigned long> all_index(root() ? static_cast<size_t>(all) : 0);
    MPI_Gatherv(index.data(), count, MPI_UNSIGNED_LONG, all_index.data(), counts.data(),
                offsets.data(), MPI_UNSIGNED_LONG, 0, MPI_COMM_WORLD);
    // The runs as bytes: plain structs, and every rank runs this same binary.
    const int bytes = static_cast<int>(sizeof(ComparisonRun));
    std::vector<int> byte_counts(counts), byte_offsets(offsets);
    for (int r = 0; r < size_; ++r) byte_counts[r] *= bytes, byte_offsets[r] *= bytes;
    std::vector<ComparisonRun> all_runs(root() ? static_cast<size_t>(all) : 0);
    MPI_Gatherv(flown.data(), count * bytes, MPI_BYTE, all_runs.data(), byte_counts.data(),
                byte_offsets.data(), MPI_BYTE, 0, MPI_COMM_WORLD);
    if (!root()) return;
    for (size_t i = 0; i < all_index.size(); ++i) {
      runs[all_index[i]] = all_runs[i];
      done[all_index[i]] = 1;
    }
#else
    (void)runs;
    (void)done;
#endif
  }

  // Ends every rank of the job at once with `code` (a rank that cannot go on).
  [[noreturn]] void abort(int code) const {
#ifdef QUADTUNE_MPI
    if (size_ > 1) MPI_Abort(MPI_COMM_WORLD, code);
#endif
    std::_Exit(code);
  }

 private:
  int rank_ = 0, size_ = 1;
  bool launched_ = false;
};

}  // namespace quadtune::tools
