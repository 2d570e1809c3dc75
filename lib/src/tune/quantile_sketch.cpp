#include "quadtune/tune/quantile_sketch.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace quadtune {

QuantileSketch::QuantileSketch()
    : log_gamma_(std::log((1.0 + kRelativeAccuracy) / (1.0 - kRelativeAccuracy))),
      gamma_(std::exp(log_gamma_)),
      offset_(static_cast<int>(std::ceil(std::log(kMinValue) / log_gamma_))) {
  // Bin 0 holds the zeros; bins 1.. the positive values from kMinValue to kMaxValue (about 6200
  // bins at α = 0.5 %: 25 kB, whatever the sample count).
  const int top = static_cast<int>(std::ceil(std::log(kMaxValue) / log_gamma_));
  bins_.assign(static_cast<size_t>(top - offset_ + 2), 0);
}

int QuantileSketch::bin_of(double v) const {
  if (!(v >= kMinValue)) return 0;
  if (v >= kMaxValue) return static_cast<int>(bins_.size()) - 1;
  const int i = static_cast<int>(std::ceil(std::log(v) / log_gamma_));
  return std::clamp(i - offset_ + 1, 1, static_cast<int>(bins_.size()) - 1);
}

double QuantileSketch::value_of(int bin) const {
  if (bin == 0) return 0.0;
  // Bin i covers (γ^(i−1), γ^i]; this point is within α relative of both ends.
  return 2.0 * std::exp((bin - 1 + offset_) * log_gamma_) / (gamma_ + 1.0);
}

void QuantileSketch::add(double v) {
  const double x = v > 0.0 ? v : 0.0;
  smallest_ = count_ == 0 ? x : std::min(smallest_, x);
  largest_ = count_ == 0 ? x : std::max(largest_, x);
  ++bins_[static_cast<size_t>(bin_of(x))];
  ++count_;
}

double QuantileSketch::quantile(double q) const {
  if (count_ == 0) return std::numeric_limits<double>::quiet_NaN();
  const long rank = std::max<long>(
      1, static_cast<long>(std::ceil(std::clamp(q, 0.0, 1.0) * static_cast<double>(count_))));
  if (rank == 1) return smallest_;  // the extremes are kept exactly
  if (rank == count_) return largest_;
  long seen = 0;
  for (size_t b = 0; b < bins_.size(); ++b) {
    seen += bins_[b];
    if (seen >= rank) return std::clamp(value_of(static_cast<int>(b)), smallest_, largest_);
  }
  return largest_;
}

}  // namespace quadtune
