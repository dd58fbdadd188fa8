// Curve features against analytic curves, their noise by bootstrap against the scatter over
// noise realisations, the curve error against a constant offset, and the confidence and trend
// arithmetic against closed forms.
#include "avatar/dem/diagnose/curve_features.h"
#include "avatar/dem/diagnose/discrepancy.h"
#include "diagnose_fixtures.h"

#include <catch2/catch.hpp>

#include <cmath>

using namespace avatar;

TEST_CASE("curve features of an analytic curve", "[diagnose]") {
  const test::AnalyticCurve a;
  const CurveFeatures f = curveFeatures(a.curves());
  // A local linear fit over a window w lowers a parabola's top by f'' w^2 / 24: 0.005 here.
  CHECK(f.peakStressRatio == Approx(a.peakRatio).epsilon(0.005));
  CHECK(std::abs(f.axialStrainAtPeak - a.peakStrain) <= 1e-3);
  CHECK(f.criticalStressRatio == Approx(a.criticalRatio).epsilon(1e-3));
  CHECK(f.maxDilatancyRate == Approx(a.maxDilatancyRate()).epsilon(0.01));
  CHECK(f.finalVolumetricStrain == Approx(a.volumetric(a.maxStrain)).margin(1e-4));
  CHECK(f.initialStiffness_Pa == Approx(a.e50_Pa()).epsilon(0.005));

  // Cut at 8 %: the critical state is read from what is left.
  FeatureOptions cut;
  cut.maxAxialStrain = 0.08;
  const CurveFeatures g = curveFeatures(a.curves(), cut);
  CHECK(g.finalVolumetricStrain == Approx(a.volumetric(0.08)).margin(2e-4));
  CHECK(g.peakStressRatio == Approx(f.peakStressRatio).epsilon(1e-6));
}

TEST_CASE("feature noise: bootstrap against the scatter over noise realisations", "[diagnose]") {
  const test::AnalyticCurve a;
  const double ratioNoise = 0.02, volumeNoise = 1e-4;  // KFSDB resolves 3e-5
  const FeatureOptions o;
  const CurveFeatures boot = featureNoise(a.curves(ratioNoise, volumeNoise, 1), o, 60, 3);
  std::vector<CurveFeatures> realised;
  for (uint32_t seed = 10; seed < 50; ++seed)
    realised.push_back(curveFeatures(a.curves(ratioNoise, volumeNoise, seed), o));
  const FeatureScatter s = featureScatter(realised);
  for (int k : {1, 3, 4, 5}) {  // the peak's strain and E50 move in steps of the grid
    INFO(CurveFeatures::names()[std::size_t(k)] << ": bootstrap " << boot[k] << " realisations "
                                                << s.sd[k]);
    CHECK(boot[k] > 0.5 * s.sd[k]);
    CHECK(boot[k] < 2.0 * s.sd[k]);
  }
  // The noisy features scatter about the exact ones.
  CHECK(std::abs(s.mean.peakStressRatio - a.peakRatio) < 0.02);
  CHECK(std::abs(s.mean.maxDilatancyRate - a.maxDilatancyRate()) < 0.03);
}

TEST_CASE("curve error of identical and offset curves", "[diagnose]") {
  const test::AnalyticCurve a;
  const TriaxialCurves m = a.curves();
  CHECK(curveError(m, m).combined == Approx(0.0).margin(1e-12));
  TriaxialCurves s = m;
  for (double& r : s.stressRatio) r += 0.05;
  for (double& v : s.volumetricStrain) v -= 0.002;
  const CurveError e = curveError(m, s);
  double lo = 1e9, hi = -1e9, vlo = 1e9, vhi = -1e9;
  for (double e1 = 0; e1 <= a.maxStrain + 1e-12; e1 += 1e-3) {
    lo = std::min(lo, a.ratio(e1));
    hi = std::max(hi, a.ratio(e1));
    vlo = std::min(vlo, a.volumetric(e1));
    vhi = std::max(vhi, a.volumetric(e1));
  }
  CHECK(e.stressRatio == Approx(0.05 / (hi - lo)).epsilon(2e-3));
  CHECK(e.volumetricStrain == Approx(0.002 / (vhi - vlo)).epsilon(2e-3));
}

TEST_CASE("discrepancy confidence and trends in closed form", "[diagnose]") {
  CurveFeatures measured, noise;
  FeatureScatter sim;
  sim.realisations = 4;
  for (int k = 0; k < CurveFeatures::kCount; ++k) {
    measured[k] = 2.0;
    noise[k] = 0.03;
    sim.sd[k] = 0.04 / std::sqrt(1.25);  // with (1 + 1/n): a variance of 0.04^2
    sim.mean[k] = 2.0 + 3 * 0.05;        // 3 standard deviations of sqrt(0.04^2 + 0.03^2)
  }
  const std::vector<Discrepancy> d = discrepancies("T", measured, noise, sim);
  REQUIRE(d.size() == std::size_t(CurveFeatures::kCount));
  CHECK(d[1].feature == std::string("peak_stress_ratio"));
  CHECK(d[1].relativeError == Approx(0.075));
  CHECK(d[1].confidence == Approx(std::erf(3 / std::sqrt(2.0))).epsilon(1e-9));

  // Errors growing by 2 per unit porosity and not with pressure.
  std::vector<TestState> states;
  std::vector<std::vector<Discrepancy>> perTest;
  const double porosity[] = {0.36, 0.38, 0.40, 0.42, 0.44, 0.46};
  for (int t = 0; t < 6; ++t) {
    states.push_back({porosity[t], t % 2 ? 1e5 : 2e5});
    std::vector<Discrepancy> row = d;
    for (Discrepancy& x : row) x.relativeError = 2.0 * (porosity[t] - 0.4) + 0.001 * ((t * 7) % 3);
    perTest.push_back(row);
  }
  const std::vector<DiscrepancyTrend> trends = discrepancyTrends(states, perTest);
  REQUIRE(trends.size() == std::size_t(2 * CurveFeatures::kCount));
  CHECK(trends[2].variable == std::string("density"));
  CHECK(trends[2].slope == Approx(2.0).epsilon(0.02));
  CHECK(trends[2].confidence > 0.999);
  CHECK(trends[3].variable == std::string("pressure"));
  // Pressure alternates between the tests: its slope (-0.13 per decade) is within its error.
  CHECK(trends[3].confidence < 0.9);
}
