#include "avatar/vdb/shape/sand_atlas.h"

#include "avatar/vdb/atomic_file.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

namespace avatar {

namespace {

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream ss(line);
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  return out;
}

/// Index of the first header cell that starts with `prefix` (headers carry units after the name).
std::size_t column(const std::vector<std::string>& header, const std::string& prefix, const std::string& path) {
  for (std::size_t c = 0; c < header.size(); ++c)
    if (header[c].rfind(prefix, 0) == 0) return c;
  throwFileError(path, "no column named '" + prefix + "...' in the header (is this a Sand Atlas table?)");
}

}  // namespace

std::vector<SandAtlasGrain> readSandAtlas(const std::string& path) {
  std::ifstream in(path);
  if (!in) throwFileError(path, "cannot open the Sand Atlas table");
  std::string line;
  if (!std::getline(in, line)) throwFileError(path, "the table is empty");
  const std::vector<std::string> header = splitCsv(line);
  const std::size_t cD = column(header, "Equivalent Diameter", path), cS = column(header, "True Sphericity", path),
                    cC = column(header, "Convexity", path), cF = column(header, "Flatness", path),
                    cE = column(header, "Elongation", path);
  std::vector<SandAtlasGrain> grains;
  while (std::getline(in, line)) {
    const std::vector<std::string> cells = splitCsv(line);
    auto number = [&](std::size_t c) {
      if (c >= cells.size()) return std::numeric_limits<double>::quiet_NaN();
      char* end = nullptr;
      const double v = std::strtod(cells[c].c_str(), &end);
      return (end == cells[c].c_str()) ? std::numeric_limits<double>::quiet_NaN() : v;
    };
    SandAtlasGrain g{number(cD), number(cF), number(cE), number(cS), number(cC)};
    if (std::isfinite(g.equivalentDiameter_um) && std::isfinite(g.flatness) && std::isfinite(g.elongation) &&
        std::isfinite(g.sphericity) && std::isfinite(g.convexity))
      grains.push_back(g);
  }
  if (grains.empty()) throwFileError(path, "the table holds no complete grain row");
  return grains;
}

double median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + long(mid), v.end());
  const double upper = v[mid];
  if (v.size() % 2) return upper;
  return 0.5 * (upper + *std::max_element(v.begin(), v.begin() + long(mid)));
}

ShapeMedians medians(const std::vector<SandAtlasGrain>& grains) {
  std::vector<double> f, e, s, c;
  for (const auto& g : grains) {
    f.push_back(g.flatness);
    e.push_back(g.elongation);
    s.push_back(g.sphericity);
    c.push_back(g.convexity);
  }
  return {median(f), median(e), median(s), median(c)};
}

}  // namespace avatar
