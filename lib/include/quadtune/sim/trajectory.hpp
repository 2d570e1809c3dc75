// A decimated time history: named columns, rows appended into storage reserved up front so the
// simulation loop does not allocate. With a sink, rows leave in blocks of kRowsPerBlock as they
// are flown, so a trajectory's memory is bounded whatever the mission's length.
#pragma once

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

namespace quadtune {

// The most rows one trajectory may log (about 300 MB of CSV, 250 MB of doubles): tools refuse
// a finer log before flying. A log has about `duration_s / dt_s / log_every_steps` rows.
inline constexpr double kMaxTrajectoryRows = 1e6;

inline double trajectory_rows(double duration_s, double dt_s, int log_every_steps) {
  return log_every_steps > 0 ? std::floor(duration_s / dt_s / log_every_steps) : 0.0;
}

// Where a streamed trajectory's rows go (e.g. a CSV file being written).
class TrajectorySink {
 public:
  virtual ~TrajectorySink() = default;
  virtual void begin(const std::vector<std::string>& columns) = 0;
  // `rows` rows of columns.size() values each, row-major.
  virtual void write_rows(const double* data, std::size_t rows) = 0;
};

class Trajectory {
 public:
  static constexpr std::size_t kRowsPerBlock = 4096;

  // Rows from now on go to `sink` in blocks (nullptr: kept here). Set before set_columns.
  void stream_to(TrajectorySink* sink) { sink_ = sink; }

  void set_columns(std::vector<std::string> names, size_t expected_rows) {
    columns_ = std::move(names);
    data_.clear();
    written_rows_ = 0;
    const size_t held = sink_ ? std::min(expected_rows + 2, kRowsPerBlock) : expected_rows + 2;
    data_.reserve(columns_.size() * held);
    if (sink_) sink_->begin(columns_);
  }
  // Appends a row; `row` must have one value per column.
  template <typename Row>
  void add_row(const Row& row) {
    assert(static_cast<size_t>(row.size()) == columns_.size());
    for (double v : row) data_.push_back(v);
    if (sink_ && rows() == kRowsPerBlock) flush();
  }
  // Hands the rows held to the sink (none without one); the flight calls it when it ends.
  void flush() {
    if (!sink_ || data_.empty()) return;
    sink_->write_rows(data_.data(), rows());
    written_rows_ += rows();
    data_.clear();  // keeps the capacity: no allocation for the next block
  }
  const std::vector<std::string>& columns() const { return columns_; }
  // The rows held here (with a sink: those not yet handed to it).
  size_t rows() const { return columns_.empty() ? 0 : data_.size() / columns_.size(); }
  // Rows handed to the sink so far.
  size_t streamed_rows() const { return written_rows_; }
  double at(size_t row, size_t col) const { return data_[row * columns_.size() + col]; }
  bool empty() const { return data_.empty(); }

 private:
  std::vector<std::string> columns_;
  std::vector<double> data_;
  TrajectorySink* sink_ = nullptr;
  size_t written_rows_ = 0;
};

}  // namespace quadtune
