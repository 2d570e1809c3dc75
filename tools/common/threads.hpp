// The OpenMP threads a tool starts for its --threads.
#pragma once

#include <omp.h>

#include <algorithm>
#include <cstdio>

namespace quadtune::tools {

// At most one thread per processor this process may run on (omp_get_num_procs honours the
// affinity mask): more threads than processors cannot make independent flights faster, results
// do not depend on the count, and each thread's stack counts against a memory limit (1024
// threads failed to start under `ulimit -v`). Says so on stderr when it gives fewer than asked.
inline int usable_threads(int asked, const char* tool) {
  const int procs = std::max(1, omp_get_num_procs());
  if (asked <= procs) return asked;
  std::fprintf(stderr, "%s: --threads %d: using %d, the processors this process may run on\n",
               tool, asked, procs);
  return procs;
}

}  // namespace quadtune::tools
