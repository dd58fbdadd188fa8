// The features of a triaxial curve that a diagnosis compares (issue: model discrepancy): initial
// stiffness, peak stress ratio and the strain at the peak, maximum dilatancy rate, critical-state
// stress ratio and final volumetric strain, and where the test observed them the final platen
// tilt, the bulging of the final radius profile and the grains' median rotation
// (observations.h). Read from the curves resampled
// on a uniform strain grid and smoothed by local linear fits, so measurement noise and the
// simulation's jitter do not pick the peak or the dilatancy rate.
#pragma once

#include "avatar/dem/diagnose/measured_test.h"

#include <array>
#include <cstdint>
#include <string>

namespace avatar {

struct FeatureOptions {
  double maxAxialStrain = 0.0;    ///< > 0: the curves are cut here (compare over one range)
  double gridStep = 5e-4;         ///< resampling step of the axial strain
  double smoothingWindow = 0.01;  ///< width of the local linear fits (axial strain)
  double criticalFraction = 0.2;  ///< critical state: mean over this last part of the range
};

struct CurveFeatures {
  static constexpr int kCount = 9;
  double initialStiffness_Pa = 0.0;  ///< E50: half the peak deviator over the strain reaching it
  double peakStressRatio = 0.0;      ///< max sigma1 / sigma3 (smoothed)
  /// Where the (smoothed) stress ratio first comes within 5 % of its rise to the peak: robust
  /// on a curve nearly flat after its peak, where the argmax wanders.
  double axialStrainAtPeak = 0.0;
  double maxDilatancyRate = 0.0;       ///< max d(eps_v) / d(eps_1), dilation positive
  double criticalStressRatio = 0.0;    ///< mean sigma1 / sigma3 over the last part of the range
  double finalVolumetricStrain = 0.0;  ///< smoothed, at the end of the range
  /// Richer observations, NaN where the curves have none: the platen's mean |tilt| over the
  /// critical-state part of the range (rad), and radiusBulging of the final radius profile.
  double finalPlatenTilt_rad = 0.0;
  double radiusBulging = 0.0;
  double medianGrainRotation_rad = 0.0;  ///< of the grains' rotations over the test

  double& operator[](int k);
  double operator[](int k) const;
  /// initial_stiffness_Pa, peak_stress_ratio, axial_strain_at_peak, max_dilatancy_rate,
  /// critical_stress_ratio, final_volumetric_strain, final_platen_tilt_rad, radius_bulging,
  /// median_grain_rotation_rad.
  static const std::array<const char*, kCount>& names();
  /// Features whose relative error is taken against their own size; the strain-like ones
  /// (axial strain at the peak, dilatancy rate, final volumetric strain) and the observations
  /// (tilt, bulging) can be near zero, so theirs is against this scale instead.
  static double scale(int k, const CurveFeatures& measured);
  /// Observations a model without them shows none of (NaN simulated: 0): the tilt (a platen
  /// that cannot tilt) and the bulging (rigid walls, a periodic cell). A simulation without
  /// grain rotations is not compared on them.
  static bool absentMeansNone(int k);
};

/// Throws (naming `what`) when the range holds too few grid points for the smoothing window.
CurveFeatures curveFeatures(const TriaxialCurves& curves, const FeatureOptions& options = {},
                            const std::string& what = "curves");

/// The curves on the uniform grid of axial strain, smoothed (value of the local linear fit),
/// and the fit's slope of the volumetric strain: what the features are read from, for plots.
struct SmoothedCurves {
  std::vector<double> axialStrain, stressRatio, volumetricStrain, dilatancyRate, q_Pa;
  std::vector<double> platenTilt_rad;  ///< empty without a tilt curve
};
SmoothedCurves smoothCurves(const TriaxialCurves& curves, const FeatureOptions& options);

/// Linear interpolation of y(x) (x ascending) at `at`, held at the end values beyond the range.
double interpolateCurve(const std::vector<double>& x, const std::vector<double>& y, double at);

/// The mean of several realisations' curves, pointwise at the first one's axial strains up to
/// where the shortest ends (one curve: itself); the tilt and the radius profile where every
/// realisation has them, and every realisation's grain rotations pooled. A diagnosis compares the
/// measured curves with this mean: each realisation's error against them carries the realisations'
/// scatter, which no number of realisations averages away; the mean's shrinks as 1 / realisations.
TriaxialCurves meanCurves(const std::vector<TriaxialCurves>& realisations);

/// Feature scatter from measurement noise alone, by a residual bootstrap: the curve's residuals
/// about its smoothed form, resampled in blocks onto the smoothed curve, and the tracked grains'
/// rotations resampled with replacement (the sample of grains a median is read from), features
/// re-read `samples` times; returns their standard deviations (0 for the one radius profile).
CurveFeatures featureNoise(const TriaxialCurves& curves, const FeatureOptions& options,
                           int samples = 40, uint32_t seed = 1);

}  // namespace avatar
