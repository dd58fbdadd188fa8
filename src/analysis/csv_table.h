// Numeric CSV tables with a header row of column names: what every analysis input is (stations,
// tracking results, contacts). Columns are found by name, so extra columns are allowed and their
// order is free; a missing column or a cell that is not a finite number is an error that names
// the file, the line and the column.
#pragma once

#include <string>
#include <unordered_map>
#include <vector>

namespace avatar {

class CsvTable {
 public:
  /// Reads `path`; lines starting with '#' and blank lines are skipped. Throws
  /// std::runtime_error "<path>:<line>: <what>" for a ragged row or a non-numeric cell.
  static CsvTable read(const std::string& path);

  bool has(const std::string& column) const { return index_.count(column) != 0; }
  /// Column position; throws naming the file and the missing column (and the columns present).
  std::size_t column(const std::string& name) const;
  std::size_t rows() const { return values_.size(); }
  double at(std::size_t row, std::size_t column) const { return values_[row][column]; }
  /// The file line a row came from (for error messages about its values).
  int lineOf(std::size_t row) const { return lines_[row]; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::vector<std::string> names_;
  std::unordered_map<std::string, std::size_t> index_;
  std::vector<std::vector<double>> values_;
  std::vector<int> lines_;
};

}  // namespace avatar
