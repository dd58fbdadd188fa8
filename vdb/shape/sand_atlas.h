// Per-grain shape tables of the Sand Atlas (Vego et al., CC BY 4.0): one row per grain with
// volume, equivalent diameter, axis lengths, true sphericity, convexity, flatness, elongation.
#pragma once

#include <string>
#include <vector>

namespace avatar {

struct SandAtlasGrain {
  double equivalentDiameter_um = 0.0;
  double flatness = 0.0;    ///< S / I
  double elongation = 0.0;  ///< I / L
  double sphericity = 0.0;
  double convexity = 0.0;
};

/// Reads a Sand Atlas CSV, finding columns by name. Rows with a missing or non-finite value are
/// skipped. Errors name the file and the missing column.
std::vector<SandAtlasGrain> readSandAtlas(const std::string& path);

/// Median of values (copy, nth_element); NaN for an empty list.
double median(std::vector<double> values);

struct ShapeMedians {
  double flatness = 0.0, elongation = 0.0, sphericity = 0.0, convexity = 0.0;
};
ShapeMedians medians(const std::vector<SandAtlasGrain>& grains);

}  // namespace avatar
