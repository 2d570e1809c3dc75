// A decimated time history: named columns, rows appended into storage reserved up front so the
// simulation loop does not allocate.
#pragma once

#include <cassert>
#include <string>
#include <vector>

namespace quadtune {

class Trajectory {
 public:
  void set_columns(std::vector<std::string> names, size_t expected_rows) {
    columns_ = std::move(names);
    data_.clear();
    data_.reserve(columns_.size() * (expected_rows + 2));
  }
  // Appends a row; `row` must have one value per column.
  template <typename Row>
  void add_row(const Row& row) {
    assert(static_cast<size_t>(row.size()) == columns_.size());
    for (double v : row) data_.push_back(v);
  }
  const std::vector<std::string>& columns() const { return columns_; }
  size_t rows() const { return columns_.empty() ? 0 : data_.size() / columns_.size(); }
  double at(size_t row, size_t col) const { return data_[row * columns_.size() + col]; }
  bool empty() const { return data_.empty(); }

 private:
  std::vector<std::string> columns_;
  std::vector<double> data_;
};

}  // namespace quadtune
