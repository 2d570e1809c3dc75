#include "quadtune/tune/quantile_sketch.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace quadtune {

QuantileSketch::QuantileSketch()
    : log_gamma_(std::log((1.0 + kRelativeAccuracy) / (1.0 - kRelativeAccuracy))),
      gamma_(std::exp(log_gamma_)),
      offset_(static_cast<int>(std::ceil(std::log(kMinValue) / log_gamma_))),
      top_(static_cast<int>(std::ceil(std::log(kMaxValue) / log_gamma_)) - offset_ + 1) {}

int QuantileSketch::bin_of(double v) const {
  if (!(v >= kMinValue)) return 0;
  if (v >= kMaxValue) return top_;
  const int i = static_cast<int>(std::ceil(std::log(v) / log_gamma_));
  return std::clamp(i - offset_ + 1, 1, top_);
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
  const int b = bin_of(x);
  if (b == 0) {
    ++zeros_;
  } else if (bins_.empty()) {
    first_ = b;
    bins_.assign(1, 1);
  } else {
    // The bins held are those from the lowest to the highest seen: widened as values come.
    if (b < first_) {
      bins_.insert(bins_.begin(), static_cast<size_t>(first_ - b), 0);
      first_ = b;
    } else if (b - first_ >= static_cast<int>(bins_.size())) {
      bins_.resize(static_cast<size_t>(b - first_ + 1), 0);
    }
    ++bins_[static_cast<size_t>(b - first_)];
  }
  ++count_;
}

double QuantileSketch::quantile(double q) const {
  if (count_ == 0) return std::numeric_limits<double>::quiet_NaN();
  const long rank = std::max<long>(
      1, static_cast<long>(std::ceil(std::clamp(q, 0.0, 1.0) * static_cast<double>(count_))));
  if (rank == 1) return smallest_;  // the extremes are kept exactly
  if (rank == count_) return largest_;
  long seen = zeros_;
  if (seen >= rank) return std::clamp(0.0, smallest_, largest_);
  for (size_t k = 0; k < bins_.size(); ++k) {
    seen += bins_[k];
    if (seen >= rank)
      return std::clamp(value_of(first_ + static_cast<int>(k)), smallest_, largest_);
  }
  return largest_;
}

}  // namespace quadtune
