// Phase separation of a greyscale image by Otsu's method (maximal between-class variance).
#pragma once

#include <vector>

namespace avatar {

struct TwoPhaseThreshold {
  float threshold = 0.f;  ///< intensities above it are the bright phase
  float darkMean = 0.f;   ///< mean intensity of each class
  float brightMean = 0.f;
};

/// Otsu over a `bins`-bin histogram between the smallest and largest value. Throws
/// std::invalid_argument for an empty or constant image (nothing to separate).
TwoPhaseThreshold otsuThreshold(const std::vector<float>& values, int bins = 256);

}  // namespace avatar
