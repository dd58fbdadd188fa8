// The diagnosis itself: calibrate the baseline on some tests, predict the others, measure what
// it gets wrong beyond scatter, then calibrate each candidate mechanism the same way and name the
// one whose prediction error on the tests not used to calibrate drops the most, significantly,
// or `none` (the baseline is adequate) or `unexplained` (it is not, and no candidate helps).
// The simulator is a parameter: the LS-DEM element test in production, anything with the same
// signature in a test of this logic.
#pragma once

#include "avatar/dem/diagnose/discrepancy.h"
#include "avatar/dem/diagnose/mechanisms.h"

#include <functional>
#include <iosfwd>
#include <stdexcept>
#include <string>
#include <vector>

namespace avatar {

/// What a simulation of a test must match: its initial state and strain range.
struct TestCondition {
  std::string id;
  double porosity0 = 0.0, cellPressure_Pa = 0.0, maxAxialStrain = 0.0;
};
TestCondition conditionOf(const MeasuredTest& test, double maxAxialStrain = 0.0);
/// Cell pressures within `relativeWidth` of the lowest of their group (sorted, each group opened
/// by the lowest pressure not yet grouped) set to the group's median: tests run at the same
/// nominal pressure then share what a simulator prepares per pressure (the porosity curve).
/// Measured pressures scatter by several percent about their nominal value (the Karlsruhe 50 kPa
/// tests read 50.4-54.3 kPa).
void shareCellPressures(std::vector<TestCondition>& conditions, double relativeWidth);

/// One realisation (seed) of a test under a model. It throws UnsupportedModel for a model it
/// cannot run at all (the diagnosis reports that candidate as not run), std::runtime_error for
/// one run that failed (scored as failed, reported); anything else ends the diagnosis.
using TestSimulator =
    std::function<TriaxialCurves(const ModelSettings&, const TestCondition&, uint32_t seed)>;

/// A model a TestSimulator cannot run at all (a form it has no boundaries for, a shape of grains
/// that does not apply). Its own type: before it, any std::invalid_argument from below a run (a
/// setup error deep in a simulation) was taken for this, and a candidate skipped silently.
struct UnsupportedModel : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

struct DiagnosisOptions {
  std::vector<std::string> candidates = {"hertz", "rolling_resistance", "membrane",
                                         "platen_rotation"};
  /// ids; empty: half the tests spread over their porosities and pressures (greedy maximin)
  std::vector<std::string> calibrationTests;
  std::size_t realisations = 2;  ///< seeds per test and parameter set
  /// Calibration budget: this x the parameters (12 missed the narrow log-modulus valley of the
  /// hidden-Hertz test; 15 found it)
  std::size_t evaluationsPerParameter = 15;
  double minimumGain = 0.3;     ///< a cause must cut the prediction error by this fraction
  double significance = 2.0;    ///< and by this many standard errors (+1 per extra parameter)
  double maxAxialStrain = 0.0;  ///< > 0: compare up to here
  /// Tests whose cell pressures lie within this fraction are simulated at one pressure
  /// (shareCellPressures); 0: each at its own.
  double pressureGroupWidth = 0.1;
  /// The calibrated parameters' uncertainty in the discrepancies' confidence: this many of the
  /// baseline's parameters, the least identified first, are profiled. Each one's indifference
  /// interval (indifferenceIntervals: where the calibration's surrogate stays within twice the
  /// calibration error's standard error of the best, or 2 % of it, whichever is larger) is run
  /// on every test at its samples (2 to 5 points, by its width), and a discrepancy counts only
  /// as far as the measured feature lies beyond what those parameters simulate. 0: off (the
  /// realisations' and the measurement's scatter only). Cost: the samples' runs on every test
  /// and realisation (a parameter found sharply: 2).
  std::size_t profiledParameters = 1;
  FeatureOptions features;
  uint32_t seed = 1;
  std::ostream* progress = nullptr;
};

struct ModelFit {
  std::string id;
  std::vector<std::string> parameterNames;
  std::vector<double> parameters;
  /// Mean curve error, of the realisations' mean curves, on the calibration tests.
  double calibrationError = 0.0;
  double predictionError = 0.0;          ///< the same on the other tests
  double predictionStandardError = 0.0;  ///< of that mean, from the realisations' scatter
  double gain = 0.0;                     ///< 1 - prediction error / the baseline's
  bool significant = false;
  std::vector<TriaxialCurves> predicted;  ///< per test, the realisations' mean, for the plots
  std::vector<double> testErrors;         ///< per test, the mean curves' curve error
  /// Per test, that error with each realisation left out in turn (jackknife; empty for one).
  std::vector<std::vector<double>> testLeaveOneOutErrors;
  /// The baseline: its profiled parameters' indifference intervals, whose samples were run on
  /// every test for the parameters' share of the confidence (DiagnosisOptions::profiledParameters),
  /// and the calibration error within which a parameter set is not told from the best.
  std::vector<IndifferenceInterval> parameterIntervals;
  double indifferenceTolerance = 0.0;
  /// Candidates: standard error of the baseline's prediction error minus this one's (the
  /// significance test's), paired over the realisations (see dropStandardError).
  double dropStandardError = 0.0;
  /// A calibration set spanning under half the tests' porosities: the candidate would have been
  /// significant but did not beat the baseline on the predicted tests within the set's
  /// densities, so its gain is where the models extrapolate, and it is not significant.
  bool gainsOnlyWhereExtrapolated = false;
};

/// Standard error of the drop in mean prediction error from `baseline` to `candidate` over the
/// tests at positions `prediction`, paired over the realisations: the jackknife of the
/// per-realisation difference of their leave-one-out errors (testLeaveOneOutErrors), test by
/// test; a test whose lists differ in length adds the two variances unpaired.
double dropStandardError(const ModelFit& baseline, const ModelFit& candidate,
                         const std::vector<std::size_t>& prediction);

struct Diagnosis {
  std::string cause;  ///< a mechanism id, "none" or "unexplained"
  ModelFit baseline;
  std::vector<ModelFit> candidates;
  std::vector<Discrepancy> discrepancies;  ///< the baseline's, on the tests it predicted
  std::vector<DiscrepancyTrend> trends;
  std::vector<std::string> calibrationTests, predictionTests;
  std::size_t simulations = 0;
  std::size_t failedSimulations = 0;  ///< runs that threw; each scored a large curve error
  std::string summary;                ///< a few human-readable lines
};

Diagnosis diagnose(const std::vector<MeasuredTest>& tests, const TestSimulator& simulate,
                   const DiagnosisOptions& options = {});

/// report.json: cause, baseline, candidates, discrepancies (written whole or not at all).
void writeDiagnosisJson(const std::string& path, const Diagnosis& diagnosis);

}  // namespace avatar
