// Percentiles of a stream in bounded memory (`quadtune-bench --samples 10000` keeps no
// per-run storage). A log-binned histogram with relative accuracy α: value v > 0 falls in bin
// i = ⌈ln v / ln γ⌉, γ = (1 + α)/(1 − α), and the bin answers 2γ^i/(γ + 1), within α·v of every
// value in it (the construction of DDSketch: Masson, Rim & Lee, VLDB 2019). Counts are
// integers, so the sketch of a batch does not depend on the order the values came in (threads,
// MPI ranks). Values below kMinValue count as 0 (answered exactly as 0), above kMaxValue in the
// top bin; every answer is clamped to [smallest, largest] value seen, which are kept exactly
// and answer ranks 1 and n (with 5 plants, p95 and p99 are the worst plant's value).
//
//   QuantileSketch s;  for (double v : values) s.add(v);
//   double p95 = s.quantile(0.95);   // nearest rank: within α of the ⌈0.95 n⌉-th smallest value
#pragma once

#include <cstdint>
#include <vector>

namespace quadtune {

class QuantileSketch {
 public:
  static constexpr double kRelativeAccuracy = 0.005;  // α: 0.5 %
  static constexpr double kMinValue = 1e-12, kMaxValue = 1e15;

  QuantileSketch();
  // v must be finite or +inf (NaN is the caller's to leave out); negative values count as 0.
  void add(double v);
  long count() const { return count_; }
  // The nearest-rank q-quantile (q in [0, 1]): within α relative of the ⌈q n⌉-th smallest value
  // (the smallest for q = 0); NaN when empty.
  double quantile(double q) const;

 private:
  int bin_of(double v) const;
  double value_of(int bin) const;

  double log_gamma_, gamma_;
  int offset_;  // bin index of kMinValue
  int top_;     // the highest bin (values at or above kMaxValue)
  // Bin 0 counts the values below kMinValue (zero); bins_[k] counts bin first_ + k, over the
  // range of bins seen so far only: a cell's sketch takes the memory its values' spread needs
  // (at most about 6200 bins, 25 kB, for values from kMinValue to kMaxValue).
  long zeros_ = 0;
  int first_ = 0;
  std::vector<uint32_t> bins_;
  long count_ = 0;
  double smallest_ = 0.0, largest_ = 0.0;
};

}  // namespace quadtune
