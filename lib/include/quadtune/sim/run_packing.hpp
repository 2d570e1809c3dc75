// A flight's status and metrics as a flat list of doubles, and back: what travels between the
// processes of a distributed tuning (tune/flight_exchange.hpp) when a rank flies a validation
// flight for rank 0. Every field round-trips bit for bit (bools as 0 and 1, a step's axis by its
// index); the final state, trajectory and estimates do not travel (a validation report holds
// status and metrics only).
#pragma once

#include <vector>

#include "quadtune/sim/mission.hpp"

namespace quadtune {

// Appends run's status and metrics to out.
void pack_run(const QuadrotorRun& run, std::vector<double>& out);

// Reads one packed run from [p, end) into *run (status and metrics; the rest left empty) and
// returns where the next one starts. Throws std::runtime_error on a short or malformed list.
const double* unpack_run(const double* p, const double* end, QuadrotorRun* run);

}  // namespace quadtune
