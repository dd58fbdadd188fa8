// What a simulation gets wrong against a measured test, beyond its own scatter: the curve error
// (normalised per quantity), per-feature discrepancies with a size and a confidence, and trends
// of the discrepancies across tests (with density and with pressure).
#pragma once

#include "avatar/dem/diagnose/curve_features.h"

#include <string>
#include <vector>

namespace avatar {

/// RMS difference of the stress ratio and of the volumetric strain on a common grid of axial
/// strain over [0, the shorter range], each over the measured curve's range of that quantity;
/// where the measured test has them, the platen tilt's, the final radius profile's and the
/// grain rotations' error terms too (observations.h; NaN otherwise); `combined` is the mean of the
/// terms there are. 0 for identical curves; a constant offset d in the stress ratio gives d /
/// range.
struct CurveError {
  double stressRatio = 0.0, volumetricStrain = 0.0, combined = 0.0;
  double platenTilt = 0.0, radiusProfile = 0.0, grainRotation = 0.0;
};
CurveError curveError(const TriaxialCurves& measured, const TriaxialCurves& simulated,
                      double maxAxialStrain = 0.0, double gridStep = 1e-3);

/// Mean and standard deviation of features over realisations (random specimens).
struct FeatureScatter {
  CurveFeatures mean, sd;
  std::size_t realisations = 0;
  /// Of the variance sd^2: realisations - 1, unless pooled over tests (poolScatter).
  double degreesOfFreedom = 0.0;
  /// The calibrated parameters' share, where estimated (parameterRange): the least and largest
  /// of the mean curve's features over the best parameters and the samples of the parameters'
  /// indifference intervals (Diagnosis: what the calibration tests cannot tell from the best).
  bool parameterRange = false;
  CurveFeatures parameterLow, parameterHigh;
  /// The mean curve's features at each of those samples, in the same order for every test
  /// (each interval's along its axis), and which interval each sample is of.
  std::vector<CurveFeatures> parameterSamples;
  std::vector<int> parameterSampleInterval;
};
FeatureScatter featureScatter(const std::vector<CurveFeatures>& realisations);

/// Each feature's scatter pooled over the tests, relative to its scale in each test's measured
/// features (CurveFeatures::scale): the pooled relative variance weighted by each test's
/// realisations - 1, and its degrees of freedom their sum. Two realisations give one degree of
/// freedom per test, and a variance that may be tiny by chance (two seeds agreeing); a cell's
/// relative scatter is much the same from test to test, so pooling gives an estimate the
/// confidence can rest on.
void poolScatter(std::vector<FeatureScatter>& perTest, const std::vector<CurveFeatures>& measured);

struct Discrepancy {
  std::string test, feature;
  double measured = 0.0, simulated = 0.0;
  double relativeError = 0.0;  ///< (simulated - measured) / CurveFeatures::scale
  /// Probability that the difference is not scatter: two-sided Student t of |d| / s, with s^2
  /// the realisations' variance (1 + 1/n) plus the measurement's (featureNoise), and the
  /// Welch-Satterthwaite degrees of freedom of that sum (n - 1 for the realisations' variance;
  /// the bootstrap's taken as known). A variance from two realisations is one degree of freedom:
  /// a normal confidence trusts it as if it were exact and flags scatter as discrepancy. Where
  /// the calibrated parameters' range is known (FeatureScatter::parameterRange), d is the miss
  /// beyond the range of what those parameters simulate (0 within it): a miss that another
  /// parameter set the calibration tests cannot tell from the best removes is the
  /// calibration's, not the model's.
  double confidence = 0.0;
  /// What the parameters the calibration cannot tell apart simulate (both `simulated` without
  /// a range), and the miss beyond that range relative to the scale (relativeError without
  /// one; 0 within it): the part of the error no such parameter set removes.
  double simulatedLow = 0.0, simulatedHigh = 0.0;
  double relativeMiss = 0.0;
  /// The relative error at each of the parameter samples (FeatureScatter::parameterSamples;
  /// NaN where a sample did not give the feature) and the sample's interval: the trends'
  /// alternatives to the best's.
  std::vector<double> sampleRelativeErrors;
  std::vector<int> sampleInterval;
};
/// How far a measured peak stress ratio must rise above the critical-state ratio (relative) for
/// the strain at the peak to be compared: below it the curve is a plateau and that
/// discrepancy's confidence is 0.
constexpr double kPeakProminence = 0.03;
/// One per feature the measured test has (the observations only where it observed them); a
/// simulated observation missing (NaN) counts as none where CurveFeatures::absentMeansNone
/// (tilt 0, bulging 0) and is left out otherwise (grain rotations).
std::vector<Discrepancy> discrepancies(const std::string& test, const CurveFeatures& measured,
                                       const CurveFeatures& measurementSd,
                                       const FeatureScatter& simulated);

/// How a feature's relative error changes across tests with a state variable (initial porosity
/// for density, log10 of the cell pressure for pressure): least-squares slope, its standard
/// error, and the confidence that the slope is not zero (two-sided Student t, tests - 2 degrees
/// of freedom); over the tests that have the feature, where at least three do. Where the
/// calibrated parameters were profiled (Discrepancy::sampleRelativeErrors), the slope is also
/// fitted at each sample and along each indifference interval (each test's error interpolated
/// linearly between
/// consecutive samples: eighths of the way, and where the slope changes sign), and the least
/// confident is reported: a trend that
/// a parameter set the calibration tests cannot tell from the best removes (a stiffness they do
/// not see, mispredicting the other pressure's tests) is the calibration's, not the model's.
struct DiscrepancyTrend {
  std::string feature, variable;  ///< variable: "density" (per unit porosity) | "pressure"
  double slope = 0.0, standardError = 0.0, confidence = 0.0;
};
struct TestState {
  double porosity0 = 0.0, cellPressure_Pa = 0.0;
};
std::vector<DiscrepancyTrend> discrepancyTrends(
    const std::vector<TestState>& states, const std::vector<std::vector<Discrepancy>>& perTest);

/// Two-sided confidence that a Student-t variable of `degreesOfFreedom` (> 0, not necessarily
/// whole; infinite: normal) lies within |t|: 2 T(|t|) - 1.
double studentConfidence(double t, double degreesOfFreedom);

}  // namespace avatar
