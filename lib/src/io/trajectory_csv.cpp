// The trajectory CSV reader (quadtune/io/report_readers.hpp): streamed, thinned past
// kMaxCsvRowsKept rows, every cell a number.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "quadtune/io/files.hpp"
#include "quadtune/io/input_error.hpp"
#include "quadtune/io/report_readers.hpp"

namespace quadtune {

const std::vector<double>* TrajectoryCsvView::column(const std::string& name) const {
  for (size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == name) return &data[i];
  return nullptr;
}

namespace {

// One line of `in` into `line` (without its '\n'), false at the end; InputError for a line
// longer than kMaxCsvLineBytes, which no trajectory has (a row is ~32 numbers).
bool csv_line(std::istream& in, std::string& line, const std::string& file, size_t number) {
  line.clear();
  for (int c; (c = in.get()) != std::char_traits<char>::eof();) {
    if (c == '\n') return true;
    line.push_back(static_cast<char>(c));
    if (line.size() > kMaxCsvLineBytes)
      throw InputError(file + ": line " + std::to_string(number) + ": longer than " +
                       std::to_string(kMaxCsvLineBytes) + " bytes");
  }
  return !line.empty();
}

}  // namespace

TrajectoryCsvView read_trajectory_csv(std::istream& in, const std::string& file,
                                      std::uintmax_t size_bytes) {
  TrajectoryCsvView c;
  c.file = file;
  std::string line;
  if (!csv_line(in, line, file, 1)) throw InputError(file + ": empty file");
  std::stringstream hs(line);
  for (std::string name; std::getline(hs, name, ',');) c.columns.push_back(name);
  if (c.columns.empty() || c.columns[0] != "t")
    throw InputError(file + ": line 1: expected a header starting with t (a quadtune trajectory)");
  c.data.resize(c.columns.size());
  const std::uintmax_t header_bytes = line.size() + 1;
  size_t number = 1, row = 0, stride = 0;
  std::vector<double> values(c.columns.size()), last(c.columns.size());
  bool last_kept = true;
  auto excerpt = [](const std::string& v) { return v.size() > 40 ? v.substr(0, 37) + "..." : v; };
  while (csv_line(in, line, file, number + 1)) {
    ++number;
    if (line.empty()) continue;
    if (stride == 0) {
      // From the first row's length, the rows the file holds: every stride-th is kept, so that
      // at most kMaxCsvRowsKept are (the last one always). Plots draw fewer points still.
      const double rows = size_bytes > header_bytes
                              ? static_cast<double>(size_bytes - header_bytes) / (line.size() + 1)
                              : 1.0;
      stride = static_cast<size_t>(std::max(1.0, std::ceil(rows / kMaxCsvRowsKept)));
    }
    std::stringstream ls(line);
    size_t k = 0;
    for (std::string cell; std::getline(ls, cell, ','); ++k) {
      char* end = nullptr;
      const double v = std::strtod(cell.c_str(), &end);
      // nan and inf are values a diverging flight logs (its failure is in the sim report):
      // kept, and left out of plots.
      if (k >= c.columns.size() || cell.empty() || *end != '\0')
        throw InputError(file + ": line " + std::to_string(number) + ": bad value \"" +
                         excerpt(cell) + "\"");
      values[k] = v;
    }
    if (k != c.columns.size())
      throw InputError(file + ": line " + std::to_string(number) + ": expected " +
                       std::to_string(c.columns.size()) + " values");
    last_kept = row % stride == 0;
    if (last_kept) {
      if (c.data[0].size() >= kMaxCsvRowsKept + 1)
        throw InputError(file + ": more rows than its size implies (is it still being written?)");
      for (size_t i = 0; i < values.size(); ++i) c.data[i].push_back(values[i]);
    } else {
      last = values;
    }
    ++row;
  }
  if (!last_kept)
    for (size_t i = 0; i < last.size(); ++i) c.data[i].push_back(last[i]);
  if (c.data[0].empty()) throw InputError(file + ": no rows after the header");
  return c;
}

TrajectoryCsvView read_trajectory_csv(const std::string& text, const std::string& file) {
  std::istringstream in(text);
  return read_trajectory_csv(in, file, text.size());
}

TrajectoryCsvView read_trajectory_csv_file(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw InputError(path + ": is a directory, not an input file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open file");
  const bool regular = fs::is_regular_file(path, ec);
  const std::uintmax_t size = regular ? fs::file_size(path, ec) : 0;
  if (regular && size > kMaxCsvBytes)
    throw InputError(path + ": larger than the " + std::to_string(kMaxCsvBytes >> 20) +
                     " MiB a trajectory CSV may have");
  if (!regular) {
    // A FIFO or device has no size: read at most the input cap of any file, then refuse.
    std::string text = read_input_file(path);
    return read_trajectory_csv(text, path);
  }
  return read_trajectory_csv(in, path, size);
}

}  // namespace quadtune
