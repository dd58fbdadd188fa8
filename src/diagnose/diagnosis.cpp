#include "avatar/dem/diagnose/diagnosis.h"

#include "avatar/vdb/atomic_file.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <numeric>
#include <ostream>
#include <sstream>
#include <stdexcept>

namespace avatar {
namespace {

/// The curve error a failed run scores: several times any real misfit (curve errors of fitted
/// models are 0.02-1.5), so calibrations avoid where runs fail.
constexpr double kFailedRunError = 5.0;

// One parameter set on a list of tests: per test (in the list's order), the curve error of the
// realisations' mean curves and that error's jackknife variance over the realisations, the
// features' scatter (when asked for) and the realisations' mean curves.
struct Evaluation {
  std::vector<double> errors, variances;
  std::vector<std::vector<double>> leaveOneOut;  ///< per test: see meanCurveError
  std::vector<FeatureScatter> features;
  std::vector<TriaxialCurves> meanCurves;

  // Mean error of the tests at `positions` (all: empty), and its standard error from the
  // realisations' scatter within each test.
  void summarise(const std::vector<std::size_t>& positions, double& mean,
                 double& standardError) const {
    double sum = 0.0, variance = 0.0;
    std::size_t tests = 0;
    for (std::size_t k = 0; k < errors.size(); ++k) {
      if (!positions.empty() && std::find(positions.begin(), positions.end(), k) == positions.end())
        continue;
      sum += errors[k];
      variance += variances[k];
      ++tests;
    }
    mean = sum / double(tests);
    standardError = std::sqrt(variance) / double(tests);
  }
  double meanError() const {
    double mean, se;
    summarise({}, mean, se);
    return mean;
  }
};

// The jackknife variance of an estimate from its leave-one-out values (m of them, m >= 2).
double jackknifeVariance(const std::vector<double>& leaveOneOut) {
  const std::size_t m = leaveOneOut.size();
  double average = 0.0, variance = 0.0;
  for (double e : leaveOneOut) average += e / double(m);
  for (double e : leaveOneOut)
    variance += (e - average) * (e - average) * double(m - 1) / double(m);
  return variance;
}

// The curve error of `mean`, the mean curves of the realisations `runs`, failed runs scoring
// kFailedRunError in proportion, and its jackknife variance (leave one realisation out; 0 for
// one realisation).
// `leaveOneOut` receives the error with each realisation left out in turn (empty below two).
void meanCurveError(const TriaxialCurves& measured, const std::vector<TriaxialCurves>& runs,
                    const TriaxialCurves& mean, std::size_t failures, double maxAxialStrain,
                    double& error, double& variance, std::vector<double>& leaveOneOut) {
  auto score = [&](std::size_t count, const TriaxialCurves& curves) {
    return (double(count) * curveError(measured, curves, maxAxialStrain).combined +
            double(failures) * kFailedRunError) /
           double(count + failures);
  };
  error = runs.empty() ? kFailedRunError : score(runs.size(), mean);
  variance = 0.0;
  leaveOneOut.clear();
  const std::size_t m = runs.size();
  if (m < 2) return;
  for (std::size_t i = 0; i < m; ++i) {
    std::vector<TriaxialCurves> others;
    for (std::size_t j = 0; j < m; ++j)
      if (j != i) others.push_back(runs[j]);
    leaveOneOut.push_back(score(others.size(), meanCurves(others)));
  }
  variance = jackknifeVariance(leaveOneOut);
}

// Where a candidate's calibration starts when it holds every baseline parameter (by name): at the
// baseline's calibrated values, its extra parameters at their lower bound (which switches
// rolling resistance off). Rolling resistance, nested in the baseline, then fits its calibration
// tests at least as well as the baseline; the boundary forms (the same two parameters in a
// cylinder) start there as a first guess. Searched from scratch, the LS-DEM rolling-resistance
// calibration (18 noisy evaluations for 3 parameters) ended worse on them than the baseline (0.228
// against 0.203), though mu_r = 0 is the baseline. Hertz replaces the stiffness and starts from
// scratch.
std::vector<std::vector<double>> nestedStart(const Mechanism& model, const ModelFit& baseline) {
  std::vector<double> start;
  std::size_t shared = 0;
  for (const ModelParameter& p : model.parameters) {
    const auto at =
        std::find(baseline.parameterNames.begin(), baseline.parameterNames.end(), p.name);
    const bool inBaseline = at != baseline.parameterNames.end();
    shared += inBaseline;
    start.push_back(inBaseline
                        ? baseline.parameters[std::size_t(at - baseline.parameterNames.begin())]
                        : p.lower);
  }
  if (shared < baseline.parameterNames.size()) return {};
  return {start};
}

class Runner {
 public:
  Runner(const std::vector<MeasuredTest>& tests, const TestSimulator& simulate,
         const DiagnosisOptions& o)
      : tests_(tests), simulate_(simulate), o_(o) {
    for (const MeasuredTest& t : tests) conditions_.push_back(conditionOf(t, o.maxAxialStrain));
    shareCellPressures(conditions_, o.pressureGroupWidth);
  }

  // Curve errors of one model's parameters on a set of tests, over the realisations.
  Evaluation evaluate(const Mechanism& model, const std::vector<double>& parameters,
                      const std::vector<std::size_t>& which, bool withFeatures) {
    const ModelSettings settings = model.settings(parameters);
    Evaluation e;
    for (std::size_t t : which) {
      std::vector<TriaxialCurves> runs;
      std::size_t failures = 0;
      std::vector<CurveFeatures> features;
      FeatureOptions f = o_.features;
      f.maxAxialStrain = conditions_[t].maxAxialStrain;
      for (std::size_t r = 0; r < o_.realisations; ++r) {
        TriaxialCurves c;
        try {
          c = simulate_(settings, conditions_[t], o_.seed + uint32_t(r));
        } catch (const UnsupportedModel&) {
          throw;  // the simulator cannot run this model at all: the caller skips it
        } catch (const std::runtime_error& failure) {
          // One run that failed (a cell squeezed below twice the grain reach, a servo that lost
          // its pressure) must not end hours of diagnosis: it scores kFailedRunError, which the
          // optimiser steers away from, and is reported.
          ++simulations;
          ++failedSimulations;
          if (firstFailure.empty())
            firstFailure = tests_[t].id + " (" + model.id + "): " + failure.what();
          ++failures;
          continue;
        }
        ++simulations;
        if (withFeatures) {
          features.push_back(curveFeatures(c, f, tests_[t].id + " (" + model.id + ")"));
        }
        runs.push_back(std::move(c));
      }
      // What the error is of: the realisations' mean curves (every realisation failed: none).
      e.meanCurves.push_back(runs.empty() ? TriaxialCurves() : meanCurves(runs));
      double error, variance;
      e.leaveOneOut.emplace_back();
      meanCurveError(tests_[t].curves, runs, e.meanCurves.back(), failures, o_.maxAxialStrain,
                     error, variance, e.leaveOneOut.back());
      e.errors.push_back(error);
      e.variances.push_back(variance);
      if (withFeatures) {
        if (features.empty())
          throw std::runtime_error("diagnose: every realisation of " + tests_[t].id + " with the " +
                                   model.id + " model failed, the last: " + firstFailure);
        // The features compared are the mean curve's, as the curve error is of the mean curve;
        // the realisations' own give the scatter. Extremes (the strain at a plateau's peak, the
        // largest dilatancy rate) of one noisy cell run high against a smooth specimen's: the
        // mean of each cell's maximum dilatancy rate was 0.28 where 12 cells' mean curve gave
        // 0.028 (hidden-control bench, 100 spheres).
        e.features.push_back(featureScatter(features));
        e.features.back().mean =
            curveFeatures(e.meanCurves.back(), f, tests_[t].id + " (" + model.id + ", mean)");
      }
    }
    return e;
  }

  // Calibrates on `calibration`, then runs every test once at the calibrated parameters: the
  // prediction error from the tests in `prediction`, the curves for the figures and, when
  // `features` is given, every test's feature scatter.
  // `baseline`, when given, is the fit of the model `model` may extend: see nestedStart.
  ModelFit fit(const Mechanism& model, const std::vector<std::size_t>& calibration,
               const std::vector<std::size_t>& prediction,
               std::vector<FeatureScatter>* features = nullptr,
               const ModelFit* baseline = nullptr) {
    if (o_.progress) *o_.progress << "diagnose: calibrating " << model.id << "\n" << std::flush;
    OptimiserOptions oo;
    oo.evaluations = o_.evaluationsPerParameter * std::max<std::size_t>(1, model.parameters.size());
    oo.seed = o_.seed;
    if (baseline) oo.start = nestedStart(model, *baseline);
    const OptimiserResult best = minimiseBayesian(
        [&](const std::vector<double>& p) {
          return evaluate(model, p, calibration, false).meanError();
        },
        parameterBox(model), oo);
    ModelFit f;
    f.id = model.id;
    for (const ModelParameter& p : model.parameters) f.parameterNames.push_back(p.name);
    f.parameters = best.best;
    f.calibrationError = best.bestValue;
    std::vector<std::size_t> all(tests_.size());
    for (std::size_t t = 0; t < all.size(); ++t) all[t] = t;
    const Evaluation e = evaluate(model, best.best, all, features != nullptr);
    e.summarise(prediction, f.predictionError, f.predictionStandardError);
    f.predicted = e.meanCurves;
    f.testErrors = e.errors;
    f.testLeaveOneOutErrors = e.leaveOneOut;
    if (features) {
      *features = e.features;
      double calibrationMean, calibrationStandardError;
      e.summarise(calibration, calibrationMean, calibrationStandardError);
      parameterRange(model, best, calibrationStandardError, all, f, *features);
    }
    if (o_.progress)
      *o_.progress << "diagnose: " << model.id << " calibration error " << f.calibrationError
                   << ", prediction error " << f.predictionError << "\n"
                   << std::flush;
    return f;
  }

  // The calibrated parameters' share of each feature's uncertainty. Where the calibration tests
  // leave a parameter free, the best point's value of it is the optimiser's chance, and a test
  // that depends on it is mispredicted by that chance: a discrepancy of the calibration, not of
  // the model. Each profiled parameter's indifference interval is run on every test at its
  // samples (its ends, and points between them no more than a quarter of the box apart; the
  // same seeds and packings as the best, so the change is the parameter's, not the cells'), and
  // the features' range over the best and those points is what the model simulates with
  // parameters the calibration cannot tell apart (discrepancies: only a miss beyond it counts). Not
  // told from the best: within twice the calibration error's standard error over the realisations,
  // floored at 2 % of the best (one realisation has no standard error, a deterministic simulator
  // none either, yet a valley flat along a parameter the calibration tests do not see leaves it
  // unknown all the same).
  void parameterRange(const Mechanism& model, const OptimiserResult& calibrated,
                      double calibrationStandardError, const std::vector<std::size_t>& all,
                      ModelFit& fit, std::vector<FeatureScatter>& features) {
    if (o_.profiledParameters == 0 || model.parameters.empty()) return;
    fit.indifferenceTolerance =
        std::max(2.0 * calibrationStandardError, 0.02 * calibrated.bestValue);
    std::vector<IndifferenceInterval> intervals =
        indifferenceIntervals(calibrated, parameterBox(model), fit.indifferenceTolerance);
    std::stable_sort(intervals.begin(), intervals.end(),
                     [](const IndifferenceInterval& a, const IndifferenceInterval& b) {
                       return a.unitWidth > b.unitWidth;  // the least identified first
                     });
    intervals.resize(std::min(intervals.size(), o_.profiledParameters));
    for (FeatureScatter& f : features) {
      f.parameterRange = true;
      f.parameterLow = f.parameterHigh = f.mean;
    }
    for (const IndifferenceInterval& interval : intervals) {
      bool ran = false;
      for (const std::vector<double>& point : interval.samples) {
        Evaluation e;
        try {
          e = evaluate(model, point, all, true);
        } catch (const std::runtime_error&) {
          continue;  // every realisation of a test failed there: counted and reported
        }
        ran = true;
        for (std::size_t t = 0; t < features.size(); ++t) {
          features[t].parameterSamples.push_back(e.features[t].mean);
          features[t].parameterSampleInterval.push_back(int(fit.parameterIntervals.size()));
        }
        for (std::size_t t = 0; t < features.size(); ++t)
          for (int k = 0; k < CurveFeatures::kCount; ++k) {
            const double x = e.features[t].mean[k];
            FeatureScatter& f = features[t];
            if (!std::isfinite(x)) continue;
            f.parameterLow[k] = std::min(f.parameterLow[k], x);
            f.parameterHigh[k] = std::max(f.parameterHigh[k], x);
          }
      }
      if (ran) fit.parameterIntervals.push_back(interval);
    }
  }

  const std::vector<TestCondition>& conditions() const { return conditions_; }
  std::size_t simulations = 0, failedSimulations = 0;
  std::string firstFailure;

 private:
  const std::vector<MeasuredTest>& tests_;
  const TestSimulator& simulate_;
  const DiagnosisOptions& o_;
  std::vector<TestCondition> conditions_;
};

// Half the tests (rounded up), spread over the states they cover: greedy maximin in
// (porosity, log10 pressure), each scaled by its range, from the densest test. Every other test
// in file order would calibrate on one pressure and predict another when files are sorted so.
std::vector<bool> spreadCalibrationSet(const std::vector<MeasuredTest>& tests) {
  const std::size_t n = tests.size(), want = (n + 1) / 2;
  std::vector<double> x(n), y(n);
  double xlo = 1e300, xhi = -1e300, ylo = 1e300, yhi = -1e300;
  for (std::size_t t = 0; t < n; ++t) {
    x[t] = tests[t].porosity0;
    y[t] = std::log10(tests[t].cellPressure_Pa);
    xlo = std::min(xlo, x[t]);
    xhi = std::max(xhi, x[t]);
    ylo = std::min(ylo, y[t]);
    yhi = std::max(yhi, y[t]);
  }
  const double xs = xhi > xlo ? xhi - xlo : 1.0, ys = yhi > ylo ? yhi - ylo : 1.0;
  std::vector<bool> chosen(n, false);
  chosen[std::size_t(std::min_element(x.begin(), x.end()) - x.begin())] = true;
  for (std::size_t k = 1; k < want; ++k) {
    std::size_t pick = 0;
    double farthest = -1.0;
    for (std::size_t t = 0; t < n; ++t) {
      if (chosen[t]) continue;
      double nearest = 1e300;
      for (std::size_t c = 0; c < n; ++c)
        if (chosen[c])
          nearest = std::min(nearest, std::hypot((x[t] - x[c]) / xs, (y[t] - y[c]) / ys));
      if (nearest > farthest + 1e-12) {
        farthest = nearest;
        pick = t;
      }
    }
    chosen[pick] = true;
  }
  return chosen;
}

std::vector<bool> namedCalibrationSet(const std::vector<MeasuredTest>& tests,
                                      const std::vector<std::string>& ids) {
  std::vector<bool> chosen(tests.size(), false);
  for (const std::string& id : ids) {
    bool found = false;
    for (std::size_t t = 0; t < tests.size(); ++t)
      if (tests[t].id == id) chosen[t] = found = true;
    if (!found)
      throw std::invalid_argument("diagnose: --calibrate names " + id +
                                  ", which is not among the measured tests");
  }
  return chosen;
}

std::string percent(double x) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(0) << 100.0 * x << " %";
  return s.str();
}

}  // namespace

// The baseline and a candidate run each test at the same seeds, on the same packings (common
// random numbers), so their errors share each realisation's scatter: the jackknife is of the
// per-realisation difference, test by test. Unpaired (the two standard errors in quadrature),
// a 400-grain candidate that removed 68 % of the error, near the hidden model's own floor, was
// 2.2 standard errors out (diagnose-hidden bench). A test whose leave-one-out lists differ in
// length (a failed run) falls back to the unpaired variance.
double dropStandardError(const ModelFit& baseline, const ModelFit& candidate,
                         const std::vector<std::size_t>& prediction) {
  double variance = 0.0;
  for (std::size_t t : prediction) {
    const auto& b = baseline.testLeaveOneOutErrors;
    const auto& c = candidate.testLeaveOneOutErrors;
    const std::size_t m = t < b.size() && t < c.size() ? b[t].size() : 0;
    if (m < 2 || c[t].size() != m) {
      // Unpaired: each one's jackknife variance, recovered from its list.
      for (const auto* list : {t < b.size() ? &b[t] : nullptr, t < c.size() ? &c[t] : nullptr})
        if (list && list->size() >= 2) variance += jackknifeVariance(*list);
      continue;
    }
    std::vector<double> differences(m);
    for (std::size_t i = 0; i < m; ++i) differences[i] = b[t][i] - c[t][i];
    variance += jackknifeVariance(differences);
  }
  return prediction.empty() ? 0.0 : std::sqrt(variance) / double(prediction.size());
}

TestCondition conditionOf(const MeasuredTest& test, double maxAxialStrain) {
  TestCondition c;
  c.id = test.id;
  c.porosity0 = test.porosity0;
  c.cellPressure_Pa = test.cellPressure_Pa;
  c.maxAxialStrain = maxAxialStrain > 0 ? std::min(maxAxialStrain, test.curves.axialStrain.back())
                                        : test.curves.axialStrain.back();
  return c;
}

void shareCellPressures(std::vector<TestCondition>& conditions, double relativeWidth) {
  if (!(relativeWidth > 0)) return;
  std::vector<std::size_t> order(conditions.size());
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return conditions[a].cellPressure_Pa < conditions[b].cellPressure_Pa;
  });
  for (std::size_t begin = 0, end; begin < order.size(); begin = end) {
    const double lowest = conditions[order[begin]].cellPressure_Pa;
    for (end = begin + 1; end < order.size() &&
                          conditions[order[end]].cellPressure_Pa <= lowest * (1 + relativeWidth);
         ++end) {
    }
    // The median of the group (the lower middle of an even count: a pressure measured).
    const double median = conditions[order[begin + (end - begin - 1) / 2]].cellPressure_Pa;
    for (std::size_t k = begin; k < end; ++k) conditions[order[k]].cellPressure_Pa = median;
  }
}

Diagnosis diagnose(const std::vector<MeasuredTest>& tests, const TestSimulator& simulate,
                   const DiagnosisOptions& o) {
  if (tests.size() < 2)
    throw std::invalid_argument("diagnose: at least two tests (one to calibrate, one to predict)");
  if (o.realisations < 1) throw std::invalid_argument("diagnose: at least one realisation");
  Diagnosis d;
  std::vector<std::size_t> calibration, prediction;
  const std::vector<bool> chosen = o.calibrationTests.empty()
                                       ? spreadCalibrationSet(tests)
                                       : namedCalibrationSet(tests, o.calibrationTests);
  for (std::size_t t = 0; t < tests.size(); ++t) {
    (chosen[t] ? calibration : prediction).push_back(t);
    (chosen[t] ? d.calibrationTests : d.predictionTests).push_back(tests[t].id);
  }
  if (calibration.empty() || prediction.empty())
    throw std::invalid_argument(
        "diagnose: the tests must split into a calibration set and a prediction set (both "
        "non-empty)");

  Runner runner(tests, simulate, o);
  const Mechanism& baseline = modelRegistry().front();
  std::vector<FeatureScatter> simulatedFeatures;
  d.baseline = runner.fit(baseline, calibration, prediction, &simulatedFeatures);

  // What the baseline gets wrong, per test and feature, beyond its scatter and the measurement's.
  std::vector<TestState> states;
  std::vector<std::vector<Discrepancy>> perTest;
  std::vector<CurveFeatures> measured, noise;
  for (std::size_t t = 0; t < tests.size(); ++t) {
    FeatureOptions f = o.features;
    f.maxAxialStrain = runner.conditions()[t].maxAxialStrain;
    measured.push_back(curveFeatures(tests[t].curves, f, tests[t].id));
    noise.push_back(featureNoise(tests[t].curves, f));
  }
  poolScatter(simulatedFeatures, measured);  // needs every test's before any is compared
  for (std::size_t t = 0; t < tests.size(); ++t) {
    perTest.push_back(discrepancies(tests[t].id, measured[t], noise[t], simulatedFeatures[t]));
    d.discrepancies.insert(d.discrepancies.end(), perTest.back().begin(), perTest.back().end());
    states.push_back({tests[t].porosity0, tests[t].cellPressure_Pa});
  }
  d.trends = discrepancyTrends(states, perTest);

  // Calibrated on a narrow band of densities, the model's other predictions extrapolate, and a
  // candidate can win there for reasons of its own (measured on the Karlsruhe tests: calibrated
  // on three dense ones, the baseline took friction 0.95 and dilated the loose ones, and a
  // boundary candidate was named, with its cylinder's density unmatched and again matched;
  // calibrated on three that span the densities, no candidate gained).
  double lo = 1.0, hi = 0.0, calibrationLo = 1.0, calibrationHi = 0.0;
  for (std::size_t t = 0; t < tests.size(); ++t) {
    lo = std::min(lo, tests[t].porosity0);
    hi = std::max(hi, tests[t].porosity0);
    if (chosen[t]) {
      calibrationLo = std::min(calibrationLo, tests[t].porosity0);
      calibrationHi = std::max(calibrationHi, tests[t].porosity0);
    }
  }
  const bool narrow = hi > lo && calibrationHi - calibrationLo < 0.5 * (hi - lo);
  // There a cause must also gain on the predicted tests within the calibration set's densities
  // (where neither model extrapolates), if any lie there.
  std::vector<std::size_t> interpolated;
  for (std::size_t t : prediction)
    if (narrow && tests[t].porosity0 >= calibrationLo && tests[t].porosity0 <= calibrationHi)
      interpolated.push_back(t);
  auto meanError = [&](const ModelFit& f, const std::vector<std::size_t>& which) {
    double sum = 0.0;
    for (std::size_t t : which) sum += f.testErrors.at(t);
    return sum / double(which.size());
  };

  // Each candidate calibrated on the same tests; its gain on the others.
  for (const std::string& id : o.candidates) {
    const Mechanism& m = findModel(id);
    ModelFit f;
    try {
      f = runner.fit(m, calibration, prediction, nullptr, &d.baseline);
    } catch (const UnsupportedModel& e) {  // the simulator cannot run this mechanism
      if (o.progress) *o.progress << "diagnose: " << id << " skipped: " << e.what() << "\n";
      f.id = id;
      f.predictionError = std::numeric_limits<double>::quiet_NaN();
      d.candidates.push_back(f);
      continue;
    }
    const double drop = d.baseline.predictionError - f.predictionError;
    f.gain = d.baseline.predictionError > 0 ? drop / d.baseline.predictionError : 0.0;
    f.dropStandardError = dropStandardError(d.baseline, f, prediction);
    const double se = f.dropStandardError;
    const double z = se > 0 ? drop / se : (drop > 0 ? 1e9 : 0.0);
    f.significant = f.gain >= o.minimumGain && z >= o.significance + double(extraParameters(m));
    if (f.significant && !interpolated.empty() &&
        meanError(f, interpolated) >= meanError(d.baseline, interpolated)) {
      f.gainsOnlyWhereExtrapolated = true;
      f.significant = false;
    }
    d.candidates.push_back(f);
  }
  d.simulations = runner.simulations;
  d.failedSimulations = runner.failedSimulations;

  const ModelFit* best = nullptr;
  for (const ModelFit& f : d.candidates)
    if (f.significant && (!best || f.gain > best->gain)) best = &f;
  bool beyondScatter = false;
  const Discrepancy* worst = nullptr;
  // The size that counts is the miss beyond what the parameters the calibration cannot tell
  // apart simulate (the whole error where they were not profiled).
  for (const Discrepancy& x : d.discrepancies)
    if (x.confidence > 0.95 && std::abs(x.relativeMiss) > 0.1) {
      beyondScatter = true;
      if (!worst || std::abs(x.relativeMiss) > std::abs(worst->relativeMiss)) worst = &x;
    }
  // A cause is named only for a baseline that misses the data beyond scatter; an adequate one
  // is `none` whatever a candidate with more freedom gains on it.
  d.cause = !beyondScatter ? "none" : best ? best->id : "unexplained";

  std::ostringstream s;
  if (worst) {
    s << "the baseline's " << worst->feature << " is " << percent(std::abs(worst->relativeError))
      << (worst->relativeError < 0 ? " low" : " high") << " on " << worst->test << " (confidence "
      << std::setprecision(3) << worst->confidence;
    if (worst->relativeMiss != worst->relativeError)
      s << "; " << percent(std::abs(worst->relativeMiss))
        << " beyond what the parameters the calibration cannot tell apart simulate";
    s << ")\n";
  } else {
    s << "the baseline matches every test within its scatter\n";
  }
  for (const DiscrepancyTrend& t : d.trends)
    if (t.confidence > 0.95 && worst && t.feature == worst->feature)
      s << "the " << t.feature << " error changes with " << t.variable << " (slope " << t.slope
        << ", confidence " << t.confidence << ")\n";
  s << "cause: " << d.cause;
  if (best && d.cause == best->id)
    s << " (" << findModel(best->id).description << "); prediction error on the tests not used "
      << "to calibrate " << std::setprecision(3) << d.baseline.predictionError << " -> "
      << best->predictionError;
  s << "\n";
  for (const IndifferenceInterval& i : d.baseline.parameterIntervals)
    s << "parameter uncertainty: the calibration tests do not tell "
      << d.baseline.parameterNames[i.axis] << " " << std::setprecision(3) << i.lowerEnd[i.axis]
      << "-" << i.upperEnd[i.axis] << " from the best " << d.baseline.parameters[i.axis]
      << " (calibration error within " << d.baseline.indifferenceTolerance
      << "); what that changes on each test is in its discrepancies' confidence\n";
  if (narrow)
    s << "note: the calibration tests span porosity " << std::setprecision(3) << calibrationLo
      << "-" << calibrationHi << " of the tests' " << lo << "-" << hi
      << ": the other predictions extrapolate in density, and a cause named may be the "
         "calibration set's (calibrate on tests that span the densities)\n";
  for (const ModelFit& f : d.candidates)
    if (f.gainsOnlyWhereExtrapolated)
      s << "note: " << f.id << " gains " << percent(f.gain)
        << " but not on the predicted tests within the calibration set's densities ("
        << interpolated.size() << "): not named\n";
  if (runner.failedSimulations > 0)
    s << runner.failedSimulations << " of " << runner.simulations
      << " simulations failed and were scored as a curve error of " << kFailedRunError
      << "; the first: " << runner.firstFailure << "\n";
  d.summary = s.str();
  return d;
}

void writeDiagnosisJson(const std::string& path, const Diagnosis& d) {
  auto number = [](double x) {
    if (!std::isfinite(x)) return std::string("null");
    std::ostringstream s;
    s << std::setprecision(9) << x;
    return s.str();
  };
  auto params = [&](const ModelFit& f) {
    std::string out = "{";
    for (std::size_t k = 0; k < f.parameters.size(); ++k)
      out += (k ? ", \"" : "\"") + f.parameterNames[k] + "\": " + number(f.parameters[k]);
    return out + "}";
  };
  writeTextAtomically(path, 9, [&](std::ostream& out) {
    out << "{\n  \"cause\": \"" << d.cause << "\",\n  \"simulations\": " << d.simulations
        << ",\n  \"failed_simulations\": " << d.failedSimulations
        << ",\n  \"baseline\": {\"params\": " << params(d.baseline)
        << ", \"calibration_error\": " << number(d.baseline.calibrationError)
        << ", \"prediction_error\": " << number(d.baseline.predictionError)
        << ", \"prediction_standard_error\": " << number(d.baseline.predictionStandardError)
        << ", \"indifference_tolerance\": " << number(d.baseline.indifferenceTolerance)
        << ", \"parameter_intervals\": [";
    for (std::size_t k = 0; k < d.baseline.parameterIntervals.size(); ++k) {
      const IndifferenceInterval& i = d.baseline.parameterIntervals[k];
      out << (k ? ", " : "") << "{\"param\": \"" << d.baseline.parameterNames[i.axis]
          << "\", \"lower\": " << number(i.lowerEnd[i.axis])
          << ", \"upper\": " << number(i.upperEnd[i.axis]) << "}";
    }
    out << "]},\n"
        << "  \"candidates\": [";
    for (std::size_t k = 0; k < d.candidates.size(); ++k) {
      const ModelFit& f = d.candidates[k];
      out << (k ? ",\n    " : "\n    ") << "{\"id\": \"" << f.id << "\", \"params\": " << params(f)
          << ", \"prediction_error\": " << number(f.predictionError)
          << ", \"prediction_standard_error\": " << number(f.predictionStandardError)
          << ", \"gain\": " << number(f.gain)
          << ", \"drop_standard_error\": " << number(f.dropStandardError)
          << ", \"gains_only_where_extrapolated\": "
          << (f.gainsOnlyWhereExtrapolated ? "true" : "false")
          << ", \"significant\": " << (f.significant ? "true" : "false") << "}";
    }
    out << "\n  ],\n  \"discrepancies\": [";
    for (std::size_t k = 0; k < d.discrepancies.size(); ++k) {
      const Discrepancy& x = d.discrepancies[k];
      out << (k ? ",\n    " : "\n    ") << "{\"test\": \"" << x.test << "\", \"feature\": \""
          << x.feature << "\", \"measured\": " << number(x.measured)
          << ", \"simulated\": " << number(x.simulated)
          << ", \"relative_error\": " << number(x.relativeError) << ", \"simulated_range\": ["
          << number(x.simulatedLow) << ", " << number(x.simulatedHigh)
          << "], \"relative_miss\": " << number(x.relativeMiss)
          << ", \"confidence\": " << number(x.confidence) << "}";
    }
    out << "\n  ]\n}\n";
  });
}

}  // namespace avatar
