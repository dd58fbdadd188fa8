#include "avatar/dem/analysis/csv_table.h"

#include "avatar/vdb/atomic_file.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace avatar {
namespace {

std::vector<std::string> splitCells(const std::string& text) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(text);
  while (std::getline(in, cell, ',')) {
    const auto first = cell.find_first_not_of(" \t\r");
    const auto last = cell.find_last_not_of(" \t\r");
    cells.push_back(first == std::string::npos ? "" : cell.substr(first, last - first + 1));
  }
  if (!text.empty() && text.back() == ',') cells.emplace_back();
  return cells;
}

bool blankOrComment(const std::string& text) {
  const auto first = text.find_first_not_of(" \t\r");
  return first == std::string::npos || text[first] == '#';
}

}  // namespace

CsvTable CsvTable::read(const std::string& path) {
  std::ifstream in(path);
  if (!in) throwFileError(path, "cannot open the table");
  CsvTable t;
  t.path_ = path;
  std::string text;
  int line = 0;
  while (std::getline(in, text)) {
    ++line;
    if (blankOrComment(text)) continue;
    std::vector<std::string> cells = splitCells(text);
    if (t.names_.empty()) {
      t.names_ = cells;
      for (std::size_t c = 0; c < cells.size(); ++c) t.index_[cells[c]] = c;
      continue;
    }
    const std::string where = path + ":" + std::to_string(line);
    if (cells.size() != t.names_.size())
      throwFileError(where, "expected " + std::to_string(t.names_.size()) +
                                " comma-separated values (the header's columns), found " +
                                std::to_string(cells.size()));
    std::vector<double> row(cells.size());
    for (std::size_t c = 0; c < cells.size(); ++c) {
      char* end = nullptr;
      row[c] = std::strtod(cells[c].c_str(), &end);
      if (cells[c].empty() || *end != '\0' || !std::isfinite(row[c]))
        throwFileError(where,
                       "column '" + t.names_[c] + "': '" + cells[c] + "' is not a finite number");
    }
    t.values_.push_back(std::move(row));
    t.lines_.push_back(line);
  }
  if (t.names_.empty()) throwFileError(path, "empty table: expected a header row of column names");
  return t;
}

std::size_t CsvTable::column(const std::string& name) const {
  const auto it = index_.find(name);
  if (it == index_.end()) {
    std::string present;
    for (const std::string& n : names_) present += (present.empty() ? "" : ",") + n;
    throwFileError(path_, "missing column '" + name + "' (columns present: " + present + ")");
  }
  return it->second;
}

}  // namespace avatar
