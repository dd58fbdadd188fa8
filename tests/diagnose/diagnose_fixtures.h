// Analytic triaxial curves with known features, for the diagnosis tests: a stress ratio rising as
// a parabola to its peak Rp at eps_p and falling smoothly to Rc (zero slope at the peak), and a
// volumetric strain whose rate is a Gaussian bump of height psi_max at eps_d less psi_0.
#pragma once

#include "avatar/dem/diagnose/measured_test.h"

#include <cmath>
#include <random>

namespace avatar::test {

struct AnalyticCurve {
  double peakRatio = 2.5, peakStrain = 0.05, criticalRatio = 1.9, decay = 0.03;
  double dilatancyPeak = 0.6, dilatancyStrain = 0.06, dilatancyWidth = 0.03, contraction = 0.2;
  double sigma3_Pa = 1e5, maxStrain = 0.25;
  int points = 500;

  double ratio(double e) const {
    if (e <= peakStrain) {
      const double x = e / peakStrain;
      return 1 + (peakRatio - 1) * x * (2 - x);
    }
    const double u = (e - peakStrain) / decay;
    return peakRatio - (peakRatio - criticalRatio) * (1 - std::exp(-u * u));
  }
  double volumetric(double e) const {
    const double s = dilatancyWidth, c = dilatancyStrain;
    return dilatancyPeak * s * std::sqrt(M_PI) / 2 * (std::erf((e - c) / s) - std::erf(-c / s)) -
           contraction * e;
  }
  double maxDilatancyRate() const { return dilatancyPeak - contraction; }
  /// Where the parabola first reaches 95 % of its rise to the peak: x (2 - x) = 0.95.
  double nearPeakStrain() const { return peakStrain * (1 - std::sqrt(0.05)); }
  /// E50: half the peak deviator is reached on the parabola at eps_p (1 - 1/sqrt 2).
  double e50_Pa() const {
    return 0.5 * (peakRatio - 1) * sigma3_Pa / (peakStrain * (1 - 1 / std::sqrt(2.0)));
  }

  /// The curves, with Gaussian noise of `ratioNoise` on the stress ratio and `volumeNoise` on
  /// the volumetric strain.
  TriaxialCurves curves(double ratioNoise = 0.0, double volumeNoise = 0.0,
                        uint32_t seed = 7) const {
    std::mt19937 rng(seed);
    std::normal_distribution<double> n(0.0, 1.0);
    TriaxialCurves c;
    for (int i = 0; i < points; ++i) {
      const double e = maxStrain * i / (points - 1);
      const double r = ratio(e) + ratioNoise * n(rng);
      c.axialStrain.push_back(e);
      c.stressRatio.push_back(r);
      c.volumetricStrain.push_back(volumetric(e) + volumeNoise * n(rng));
      c.q_Pa.push_back((r - 1) * sigma3_Pa);
      c.p_Pa.push_back(sigma3_Pa * (r + 2) / 3);
    }
    return c;
  }
};

}  // namespace avatar::test
