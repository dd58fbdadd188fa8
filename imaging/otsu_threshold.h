// Phase separation of a greyscale image by Otsu's method (maximal between-class variance).
#pragma once

#include <vector>

namespace avatar {

struct TwoPhaseThreshold {
  float threshold = 0.f;  ///< intensities above it are the bright phase
  float darkMean = 0.f;   ///< mean intensity of each class
  float brightMean = 0.f;
  /// The most frequent intensity of each class (histogram peak, parabola-refined): the phase's
  /// own intensity, where the class means are pulled towards each other by the partial-volume
  /// voxels of the edges (a D = 20 grain: bright mean 0.87 of the contrast, mode 1.00).
  float darkMode = 0.f;
  float brightMode = 0.f;
};

/// Otsu over a `bins`-bin histogram (1024 bins for the modes) between the smallest and largest
/// value. Throws std::invalid_argument for an empty or constant image (nothing to separate).
TwoPhaseThreshold otsuThreshold(const std::vector<float>& values, int bins = 256);

}  // namespace avatar
