#include "avatar/dem/diagnose/discrepancy.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace avatar {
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
  c.combined = 0.5 * (c.stressRatio + c.volumetricStrain);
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
  return s;
}

std::vector<Discrepancy> discrepancies(const std::string& test, const CurveFeatures& measured,
                                       const CurveFeatures& measurementSd,
                                       const FeatureScatter& simulated) {
  std::vector<Discrepancy> out;
  const double n = double(std::max<std::size_t>(simulated.realisations, 1));
  for (int k = 0; k < CurveFeatures::kCount; ++k) {
    Discrepancy d;
    d.test = test;
    d.feature = CurveFeatures::names()[std::size_t(k)];
    d.measured = measured[k];
    d.simulated = simulated.mean[k];
    const double difference = d.simulated - d.measured;
    d.relativeError = difference / CurveFeatures::scale(k, measured);
    // The realisations' spread (a new realisation's, and their mean's) and the measurement's.
    const double s = std::sqrt(simulated.sd[k] * simulated.sd[k] * (1.0 + 1.0 / n) +
                               measurementSd[k] * measurementSd[k]);
    d.confidence = s > 0 ? std::erf(std::abs(difference) / (std::sqrt(2.0) * s))
                         : (difference != 0 ? 1.0 : 0.0);
    out.push_back(d);
  }
  return out;
}

std::vector<DiscrepancyTrend> discrepancyTrends(
    const std::vector<TestState>& states, const std::vector<std::vector<Discrepancy>>& perTest) {
  if (states.size() != perTest.size())
    throw std::invalid_argument("discrepancy trends: one state per test");
  std::vector<DiscrepancyTrend> out;
  if (states.size() < 3) return out;  // a slope and its error need at least three tests
  for (int k = 0; k < CurveFeatures::kCount; ++k)
    for (const char* variable : {"density", "pressure"}) {
      std::vector<double> x, y;
      for (std::size_t t = 0; t < states.size(); ++t) {
        x.push_back(std::string(variable) == "density" ? states[t].porosity0
                                                       : std::log10(states[t].cellPressure_Pa));
        y.push_back(perTest[t][std::size_t(k)].relativeError);
      }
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
      DiscrepancyTrend t;
      t.feature = CurveFeatures::names()[std::size_t(k)];
      t.variable = variable;
      if (!(sxx > 1e-12 * (1 + mx * mx))) {  // all tests at one state: no trend to read
        out.push_back(t);
        continue;
      }
      t.slope = sxy / sxx;
      double sse = 0;
      for (std::size_t i = 0; i < x.size(); ++i) {
        const double r = y[i] - my - t.slope * (x[i] - mx);
        sse += r * r;
      }
      t.standardError = std::sqrt(sse / (n - 2) / sxx);
      t.confidence = t.standardError > 0
                         ? std::erf(std::abs(t.slope) / (std::sqrt(2.0) * t.standardError))
                         : 1.0;
      out.push_back(t);
    }
  return out;
}

}  // namespace avatar
