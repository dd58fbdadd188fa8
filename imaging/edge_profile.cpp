#include "avatar/imaging/edge_profile.h"

#include <algorithm>
#include <cmath>

namespace avatar {

namespace {
constexpr double kSqrt2Pi = 2.5066282746310002;
}

double inverseNormalCdf(double u) {
  double x = (u - 0.5) * kSqrt2Pi;
  for (int it = 0; it < 6; ++it) x -= (0.5 * std::erfc(-x / std::sqrt(2.0)) - u) / (std::exp(-0.5 * x * x) / kSqrt2Pi);
  return x;
}

double edgeDistance_vox(double intensity, const PhaseModel& phases, double* slope) {
  const double g = phases.grainMean, v = phases.voidMean, sigma = std::max(0.3, phases.edgeBlur_vox);
  const double raw = (intensity - v) / (g - v);
  const double u = std::clamp(raw, 0.01, 0.99);
  const double q = inverseNormalCdf(u);
  if (slope) *slope = (raw == u) ? -sigma / (std::exp(-0.5 * q * q) / kSqrt2Pi) / (g - v) : 0.0;
  return -sigma * q;
}

}  // namespace avatar
