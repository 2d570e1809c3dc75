// Robust tuning samples plants, never controllers (DESIGN principle 3): each sample multiplies
// the scenario's plant by factors drawn uniformly in [1 − a, 1 + a] for each group below, and
// may weaken one motor. The same seed gives the same samples on any machine and thread count
// (a fixed 64-bit Mersenne Twister and our own mapping to [0, 1), not std::*_distribution).
//
//   RobustOptions r;  r.samples = 8;  r.seed = 1;
//   std::vector<PlantSample> plants = sample_plants(r);   // plants[0] is the nominal plant
//   Scenario s = perturbed(builtin_scenario("aerodrome").value(), plants[3]);
#pragma once

#include <array>
#include <cstdint>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "quadtune/reference/scenario.hpp"

namespace quadtune {

enum class RobustAggregate { kMean, kWorst };

struct RobustOptions {
  int samples = 0;          // sampled plants besides the nominal one (0: nominal only)
  unsigned long seed = 0;   // samples depend on this alone
  double mass = 0.20;       // ± fraction of the mass (the whole mass profile)
  double inertia = 0.20;    // ± fraction of Ix, Iy, Iz, drawn independently
  double drag = 0.30;       // ± fraction of Kfax … Kfdz, drawn independently
  double lift = 0.10;       // ± fraction of the lift coefficient Kp
  double rotor = 0.10;      // ± fraction of the rotor drag coefficient C_D and the motor gain b
  double weak_motor = 0.0;  // > 0: one motor per sample, drawn at random, delivers 1 − this
  RobustAggregate aggregate = RobustAggregate::kMean;  // what the tuner minimises per scenario
};

// One plant: factors on vehicle fields (multiplied into the scenario's own perturbation).
struct PlantSample {
  std::vector<std::pair<std::string, double>> scale;
  double mass_scale = 1.0;
  int weak_motor = -1;  // index 0..3, or −1
  double weak_motor_efficiency = 1.0;
  std::uint64_t noise_stream = 0;  // the sample's index: each plant its own sensor noise
};

// The plants one at a time, for batches too large to hold (quadtune-bench --samples 100000):
// the nominal plant, then the samples, each next() the same as sample_plants()[k].
class PlantSampler {
 public:
  explicit PlantSampler(const RobustOptions& r) : r_(r), rng_(r.seed) {}
  size_t size() const { return static_cast<size_t>(r_.samples) + 1; }
  PlantSample next();

 private:
  RobustOptions r_;
  std::mt19937_64 rng_;
  size_t drawn_ = 0;
};

// samples + 1 plants: the nominal plant first, then the samples.
std::vector<PlantSample> sample_plants(const RobustOptions& r);

// The scenario flown on plant p.
Scenario perturbed(const Scenario& s, const PlantSample& p);

// A one-line description for reports, e.g. "mass x1.12, Ix x0.93, ..., motor 2 at 80 %".
std::string describe(const PlantSample& p);

}  // namespace quadtune
