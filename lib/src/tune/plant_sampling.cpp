#include "quadtune/tune/plant_sampling.hpp"

#include <cstdio>

namespace quadtune {
namespace {

// Uniform in [0, 1) from the top 53 bits: the same on every standard library.
double unit_uniform(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

double factor(std::mt19937_64& rng, double spread) {
  return 1.0 + spread * (2.0 * unit_uniform(rng) - 1.0);
}

}  // namespace

PlantSample PlantSampler::next() {
  PlantSample p;
  p.noise_stream = drawn_;
  if (drawn_++ == 0) return p;  // nominal
  // Every draw is taken whatever the spreads, so one spread set to 0 leaves the others alone.
  p.mass_scale = factor(rng_, r_.mass);
  for (const char* f : {"Ix", "Iy", "Iz"}) p.scale.emplace_back(f, factor(rng_, r_.inertia));
  for (const char* f : {"Kfax", "Kfay", "Kfaz", "Kfdx", "Kfdy", "Kfdz"})
    p.scale.emplace_back(f, factor(rng_, r_.drag));
  p.scale.emplace_back("lift_coefficient", factor(rng_, r_.lift));
  p.scale.emplace_back("drag_coefficient", factor(rng_, r_.rotor));
  p.scale.emplace_back("motor.b", factor(rng_, r_.rotor));
  const int motor = static_cast<int>(unit_uniform(rng_) * 4.0);
  if (r_.weak_motor > 0.0) {
    p.weak_motor = motor;
    p.weak_motor_efficiency = 1.0 - r_.weak_motor;
  }
  return p;
}

std::vector<PlantSample> sample_plants(const RobustOptions& r) {
  PlantSampler sampler(r);
  std::vector<PlantSample> out;
  out.reserve(sampler.size());
  for (size_t k = 0; k < sampler.size(); ++k) out.push_back(sampler.next());
  return out;
}

Scenario perturbed(const Scenario& s, const PlantSample& p) {
  Scenario out = s;
  for (const auto& f : p.scale) out.plant.scale.push_back(f);
  out.plant.mass_scale *= p.mass_scale;
  if (p.weak_motor >= 0) out.plant.motor_efficiency[p.weak_motor] *= p.weak_motor_efficiency;
  out.plant.noise_stream = p.noise_stream;
  return out;
}

std::string describe(const PlantSample& p) {
  if (p.scale.empty() && p.mass_scale == 1.0 && p.weak_motor < 0) return "nominal";
  char buf[64];
  std::snprintf(buf, sizeof buf, "mass x%.3f", p.mass_scale);
  std::string s = buf;
  for (const auto& [name, f] : p.scale) {
    std::snprintf(buf, sizeof buf, ", %s x%.3f", name.c_str(), f);
    s += buf;
  }
  if (p.weak_motor >= 0) {
    std::snprintf(buf, sizeof buf, ", motor %d at %.0f %%", p.weak_motor + 1,
                  100.0 * p.weak_motor_efficiency);
    s += buf;
  }
  return s;
}

}  // namespace quadtune
