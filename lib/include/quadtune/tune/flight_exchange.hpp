// The processes a tuning run's flights are spread over. Rank 0 runs the optimizer;
// every evaluation's cases (scenario × plant, for every candidate of a batch) are split
// k ≡ rank (mod size) and each rank returns its part in that fixed order, so the result is the
// one-process result bit for bit. The library never starts processes:
// tools/common/mpi_batch.hpp implements this over MPI (Open MPI under mpirun or srun).
#pragma once

#include <vector>

namespace quadtune {

class FlightExchange {
 public:
  virtual ~FlightExchange() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  // Rank 0's `job` to every rank (on the others it is replaced by rank 0's).
  virtual void broadcast(std::vector<double>& job) = 0;
  // Every rank's `part` to rank 0, in rank order; the other ranks get an empty list.
  virtual std::vector<std::vector<double>> gather(const std::vector<double>& part) = 0;
};

}  // namespace quadtune
