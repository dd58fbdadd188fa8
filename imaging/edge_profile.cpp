#include "avatar/imaging/edge_profile.h"

#include <algorithm>
#include <cmath>

namespace avatar {

namespace {
constexpr double kSqrt2Pi = 2.5066282746310002;
}

double inverseNormalCdf(double u) {
  // Acklam's rational approximation (relative error 1.2e-9), then one Halley step: no loop,
  // since tracking evaluates it for every point at every iteration.
  static constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,
                                 -2.759285104469687e+02, 1.383577518672690e+02,
                                 -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02,
                                 -1.556989798598866e+02, 6.680131188771972e+01,
                                 -1.328068155288572e+01};
  static constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01,
                                 -2.400758277161838e+00, -2.549732539343734e+00,
                                 4.374664141464968e+00,  2.938163982698783e+00};
  static constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01,
                                 2.445134137142996e+00, 3.754408661907416e+00};
  double x;
  if (u < 0.02425) {
    const double q = std::sqrt(-2.0 * std::log(u));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  } else if (u > 1.0 - 0.02425) {
    const double q = std::sqrt(-2.0 * std::log(1.0 - u));
    x = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  } else {
    const double q = u - 0.5, r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
  }
  const double e = 0.5 * std::erfc(-x / std::sqrt(2.0)) - u;
  const double step = e * kSqrt2Pi * std::exp(0.5 * x * x);
  return x - step / (1.0 + 0.5 * x * step);
}

double edgeDistance_vox(double intensity, const PhaseModel& phases, double* slope) {
  const double g = phases.grainMean, v = phases.voidMean,
               sigma = std::max(0.3, phases.edgeBlur_vox);
  const double raw = (intensity - v) / (g - v);
  const double u = std::clamp(raw, 0.01, 0.99);
  const double q = inverseNormalCdf(u);
  if (slope) *slope = (raw == u) ? -sigma / (std::exp(-0.5 * q * q) / kSqrt2Pi) / (g - v) : 0.0;
  return -sigma * q;
}

}  // namespace avatar
