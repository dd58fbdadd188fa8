#include "avatar/dem/diagnose/discrepancy.h"

#include "avatar/dem/diagnose/observations.h"

#include <boost/math/distributions/students_t.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace avatar {

double studentConfidence(double t, double nu) {
  if (!(nu > 0)) throw std::invalid_argument("Student t: degrees of freedom must be positive");
  if (!std::isfinite(nu) || nu > 1e7) return std::erf(std::abs(t) / std::sqrt(2.0));
  const boost::math::students_t_distribution<double> student(nu);
  return 2.0 * boost::math::cdf(student, std::abs(t)) - 1.0;
}

CurveError curveError(const TriaxialCurves& m, const TriaxialCurves& s, double maxAxialStrain,
                      double gridStep) {
  double end = std::min(m.axialStrain.back(), s.axialStrain.back());
  if (maxAxialStrain > 0) end = std::min(end, maxAxialStrain);
  const double start = std::max(m.axialStrain.front(), s.axialStrain.front());
  if (!(end > start)) throw std::invalid_argument("curve error: the curves share no strain range");
  double sumRatio = 0, sumVolume = 0;
  double ratioLo = 1e300, ratioHi = -1e300, volumeLo = 1e300, volumeHi = -1e300;
  int n = 0;
  for (double e = start; e <= end + 1e-12; e += gridStep, ++n) {
    const double mr = interpolateCurve(m.axialStrain, m.stressRatio, e);
    const double mv = interpolateCurve(m.axialStrain, m.volumetricStrain, e);
    const double dr = interpolateCurve(s.axialStrain, s.stressRatio, e) - mr;
    const double dv = interpolateCurve(s.axialStrain, s.volumetricStrain, e) - mv;
    sumRatio += dr * dr;
    sumVolume += dv * dv;
    ratioLo = std::min(ratioLo, mr);
    ratioHi = std::max(ratioHi, mr);
    volumeLo = std::min(volumeLo, mv);
    volumeHi = std::max(volumeHi, mv);
  }
  CurveError c;
  // A flat measured quantity would divide by zero: its range is floored at 1e-3 (a stress ratio
  // 0.001, a volumetric strain 0.1 %).
  c.stressRatio = std::sqrt(sumRatio / n) / std::max(ratioHi - ratioLo, 1e-3);
  c.volumetricStrain = std::sqrt(sumVolume / n) / std::max(volumeHi - volumeLo, 1e-3);
  c.platenTilt = platenTiltError(m, s, start, end, gridStep);
  c.radiusProfile = radiusProfileError(m.finalRadius, s.finalRadius);
  c.grainRotation = grainRotationError(m.grainRotation_rad, s.grainRotation_rad);
  double sum = c.stressRatio + c.volumetricStrain, terms = 2;
  for (double observed : {c.platenTilt, c.radiusProfile, c.grainRotation})
    if (std::isfinite(observed)) {
      sum += observed;
      ++terms;
    }
  c.combined = sum / terms;
  return c;
}

FeatureScatter featureScatter(const std::vector<CurveFeatures>& r) {
  if (r.empty()) throw std::invalid_argument("feature scatter: no realisations");
  FeatureScatter s;
  s.realisations = r.size();
  const double n = double(r.size());
  for (const CurveFeatures& f : r)
    for (int k = 0; k < CurveFeatures::kCount; ++k) s.mean[k] += f[k] / n;
  if (r.size() > 1)
    for (int k = 0; k < CurveFeatures::kCount; ++k) {
      double sum = 0;
      for (const CurveFeatures& f : r) sum += (f[k] - s.mean[k]) * (f[k] - s.mean[k]);
      s.sd[k] = std::sqrt(sum / (n - 1));
    }
  s.degreesOfFreedom = n - 1;
  return s;
}

void poolScatter(std::vector<FeatureScatter>& perTest, const std::vector<CurveFeatures>& measured) {
  if (perTest.size() != measured.size())
    throw std::invalid_argument("pool scatter: one measured feature set per test");
  for (int k = 0; k < CurveFeatures::kCount; ++k) {
    double sum = 0.0, dof = 0.0;
    for (std::size_t t = 0; t < perTest.size(); ++t) {
      const double nu = double(perTest[t].realisations) - 1.0;
      const double relative = perTest[t].sd[k] / CurveFeatures::scale(k, measured[t]);
      if (nu < 1 || !std::isfinite(relative)) continue;  // a test without the observation
      sum += nu * relative * relative;
      dof += nu;
    }
    if (dof < 1) continue;  // one realisation each: nothing to pool
    for (std::size_t t = 0; t < perTest.size(); ++t) {
      if (!std::isfinite(measured[t][k])) continue;
      perTest[t].sd[k] = std::sqrt(sum / dof) * CurveFeatures::scale(k, measured[t]);
      perTest[t].degreesOfFreedom = dof;
    }
  }
}

std::vector<Discrepancy> discrepancies(const std::string& test, const CurveFeatures& measured,
                                       const CurveFeatures& measurementSd,
                                       const FeatureScatter& simulated) {
  std::vector<Discrepancy> out;
  const double n = double(std::max<std::size_t>(simulated.realisations, 1));
  for (int k = 0; k < CurveFeatures::kCount; ++k) {
    if (!std::isfinite(measured[k])) continue;  // an observation this test does not have
    // A simulation without the observation shows none (no tilt, a uniform radius), or cannot
    // be compared on it (grain rotations).
    const bool simulatedHasIt = std::isfinite(simulated.mean[k]);
    if (!simulatedHasIt && !CurveFeatures::absentMeansNone(k)) continue;
    Discrepancy d;
    d.test = test;
    d.feature = CurveFeatures::names()[std::size_t(k)];
    d.measured = measured[k];
    d.simulated = simulatedHasIt ? simulated.mean[k] : 0.0;
    const double difference = d.simulated - d.measured;
    d.relativeError = difference / CurveFeatures::scale(k, measured);
    // The realisations' spread (a new realisation's, and their mean's) and the measurement's.
    const double sd = simulatedHasIt && std::isfinite(simulated.sd[k]) ? simulated.sd[k] : 0.0;
    const double realisationVariance = sd * sd * (1.0 + 1.0 / n);
    const double noise = std::isfinite(measurementSd[k]) ? measurementSd[k] : 0.0;
    const double measurementVariance = noise * noise;
    const double variance = realisationVariance + measurementVariance;
    // The calibrated parameters' share: where the calibration tests leave a parameter free, the
    // equally good parameters simulate this test over a range, and only the miss beyond it is
    // the model's.
    d.simulatedLow = d.simulatedHigh = d.simulated;
    double miss = difference;
    if (simulatedHasIt && simulated.parameterRange && std::isfinite(simulated.parameterLow[k]) &&
        std::isfinite(simulated.parameterHigh[k])) {
      d.simulatedLow = std::min(d.simulated, simulated.parameterLow[k]);
      d.simulatedHigh = std::max(d.simulated, simulated.parameterHigh[k]);
      miss = d.measured < d.simulatedLow    ? d.simulatedLow - d.measured
             : d.measured > d.simulatedHigh ? d.simulatedHigh - d.measured
                                            : 0.0;
    }
    d.relativeMiss = miss / CurveFeatures::scale(k, measured);
    d.sampleInterval = simulated.parameterSampleInterval;
    for (const CurveFeatures& sample : simulated.parameterSamples)
      d.sampleRelativeErrors.push_back(
          std::isfinite(sample[k]) ? (sample[k] - d.measured) / CurveFeatures::scale(k, measured)
                                   : std::numeric_limits<double>::quiet_NaN());
    // Welch-Satterthwaite: all the uncertainty in the estimated variance is the realisations'
    // (the bootstrap's taken as known).
    const double nu = simulated.degreesOfFreedom > 0 ? simulated.degreesOfFreedom : n - 1;
    const double dof = realisationVariance > 0 && nu > 0
                           ? variance * variance / (realisationVariance * realisationVariance / nu)
                           : std::numeric_limits<double>::infinity();
    d.confidence =
        variance > 0 ? studentConfidence(miss / std::sqrt(variance), dof) : (miss != 0 ? 1.0 : 0.0);
    // A measured curve without a peak (a plateau: a loose specimen) has no strain at its peak
    // to miss: reported, never held against the model. In the 400-grain hidden-mechanism
    // control a plateau 1.4 % above its critical state was "163 % high, confidence 0.996"
    // against the true model itself, and made the control `unexplained`.
    if (std::string(CurveFeatures::names()[std::size_t(k)]) == "axial_strain_at_peak" &&
        !(measured.peakStressRatio > (1.0 + kPeakProminence) * measured.criticalStressRatio))
      d.confidence = 0.0;
    out.push_back(d);
  }
  return out;
}

namespace {

/// Least-squares slope of y on x, its standard error and the confidence that it is not zero.
void fitTrend(const std::vector<double>& x, const std::vector<double>& y, DiscrepancyTrend& t) {
  const double n = double(x.size());
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    mx += x[i] / n;
    my += y[i] / n;
  }
  double sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxx += (x[i] - mx) * (x[i] - mx);
    sxy += (x[i] - mx) * (y[i] - my);
  }
  t.slope = t.standardError = t.confidence = 0.0;
  if (!(sxx > 1e-12 * (1 + mx * mx))) return;  // all tests at one state: no trend to read
  t.slope = sxy / sxx;
  double sse = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double r = y[i] - my - t.slope * (x[i] - mx);
    sse += r * r;
  }
  t.standardError = std::sqrt(sse / (n - 2) / sxx);
  t.confidence = t.standardError > 0 ? studentConfidence(t.slope / t.standardError, n - 2) : 1.0;
}

}  // namespace

std::vector<DiscrepancyTrend> discrepancyTrends(
    const std::vector<TestState>& states, const std::vector<std::vector<Discrepancy>>& perTest) {
  if (states.size() != perTest.size())
    throw std::invalid_argument("discrepancy trends: one state per test");
  std::vector<DiscrepancyTrend> out;
  if (states.size() < 3) return out;  // a slope and its error need at least three tests
  for (int k = 0; k < CurveFeatures::kCount; ++k)
    for (const char* variable : {"density", "pressure"}) {
      const std::string feature = CurveFeatures::names()[std::size_t(k)];
      std::vector<double> x;
      std::vector<const Discrepancy*> found;
      for (std::size_t t = 0; t < states.size(); ++t) {
        const auto has = std::find_if(perTest[t].begin(), perTest[t].end(),
                                      [&](const Discrepancy& d) { return d.feature == feature; });
        if (has == perTest[t].end()) continue;  // an observation this test does not have
        x.push_back(std::string(variable) == "density" ? states[t].porosity0
                                                       : std::log10(states[t].cellPressure_Pa));
        found.push_back(&*has);
      }
      if (x.size() < 3) continue;
      DiscrepancyTrend t;
      t.feature = feature;
      t.variable = variable;
      std::vector<double> y;
      for (const Discrepancy* d : found) y.push_back(d->relativeError);
      fitTrend(x, y, t);
      // At each parameter sample every test has, and between consecutive samples of one
      // interval: the least confident slope is kept.
      const Discrepancy& first = *found.front();
      const std::size_t samples = first.sampleRelativeErrors.size();
      auto usable = [&](std::size_t s) {
        for (const Discrepancy* d : found)
          if (d->sampleRelativeErrors.size() != samples ||
              !std::isfinite(d->sampleRelativeErrors[s]))
            return false;
        return true;
      };
      for (std::size_t s = 0; s < samples; ++s) {
        if (first.sampleInterval.size() != samples || !usable(s)) continue;
        const bool segment = s + 1 < samples &&
                             first.sampleInterval[s] == first.sampleInterval[s + 1] &&
                             usable(s + 1);
        auto along = [&](double w) {
          y.clear();
          for (const Discrepancy* d : found)
            y.push_back(w == 0.0 ? d->sampleRelativeErrors[s]
                                 : (1 - w) * d->sampleRelativeErrors[s] +
                                       w * d->sampleRelativeErrors[s + 1]);
          DiscrepancyTrend alternative = t;
          fitTrend(x, y, alternative);
          return alternative;
        };
        // The slope is linear in w: where it changes sign between the samples, a parameter there
        // has none (of a nearly noiseless simulator even a slope 1e-3 is confident).
        std::vector<double> weights = {0.0};  // the sample itself
        if (segment) {
          const double s0 = along(0.0).slope, s1 = along(1.0).slope;
          for (int eighth = 1; eighth <= 8; ++eighth) weights.push_back(eighth / 8.0);
          if (s0 * s1 < 0) weights.push_back(s0 / (s0 - s1));
        }
        for (double w : weights) {
          const DiscrepancyTrend alternative = along(w);
          if (alternative.confidence < t.confidence) t = alternative;
        }
      }
      out.push_back(t);
    }
  return out;
}

}  // namespace avatar
