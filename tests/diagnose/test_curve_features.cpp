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
  CHECK(std::abs(f.axialStrainAtPeak - a.nearPeakStrain()) <= 1e-3);  // 95 % of the rise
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

TEST_CASE("mean curves of realisations on different strain grids", "[diagnose]") {
  // Two realisations of straight lines, sampled at different strains and ending apart: their
  // mean is the mean line, at the first one's strains up to the shorter end.
  TriaxialCurves a, b;
  for (int i = 0; i <= 100; ++i) {
    const double e = 1e-3 * i;  // to 0.1
    a.axialStrain.push_back(e);
    a.stressRatio.push_back(1.0 + 10.0 * e);
    a.volumetricStrain.push_back(-0.1 * e);
    a.q_Pa.push_back(1e5 + 1e6 * e);
    a.p_Pa.push_back(1e5);
  }
  for (int i = 0; i <= 45; ++i) {
    const double e = 1.7e-3 * i;  // to 0.0765
    b.axialStrain.push_back(e);
    b.stressRatio.push_back(3.0 + 20.0 * e);
    b.volumetricStrain.push_back(0.3 * e);
    b.q_Pa.push_back(3e5 + 1e6 * e);
    b.p_Pa.push_back(2e5);
  }
  const TriaxialCurves m = meanCurves({a, b});
  REQUIRE(m.size() == 77);  // a's strains 0 ... 0.076
  for (std::size_t i = 0; i < m.size(); ++i) {
    const double e = m.axialStrain[i];
    CHECK(e == a.axialStrain[i]);
    CHECK(m.stressRatio[i] == Approx(2.0 + 15.0 * e).margin(1e-12));
    CHECK(m.volumetricStrain[i] == Approx(0.1 * e).margin(1e-12));
    CHECK(m.q_Pa[i] == Approx(2e5 + 1e6 * e).epsilon(1e-12));
    CHECK(m.p_Pa[i] == Approx(1.5e5).epsilon(1e-12));
  }
  // One realisation is itself, to the bit: a one-realisation diagnosis is unchanged by the mean.
  CHECK(meanCurves({b}).axialStrain == b.axialStrain);
  CHECK(meanCurves({b}).stressRatio == b.stressRatio);
  CHECK_THROWS(meanCurves({}));
}

TEST_CASE("feature scatter pooled over tests relative to each test's scale", "[diagnose]") {
  // Peak stress ratios of scale 2 and 4, standard deviations 0.2 and 0.8 from 3 realisations
  // each: relative variances 0.01 and 0.04, pooled (2 x 0.01 + 2 x 0.04) / 4 = 0.025 on 4
  // degrees of freedom. The strain at the peak, 0.002 (its scale floored to 1 %) and 0.05 with
  // standard deviations 1e-4 and 1.5e-3, 0.01 and 0.03 relative, pools to
  // sqrt((1e-4 + 9e-4) / 2) = 0.0224 relative.
  std::vector<CurveFeatures> measured(2);
  std::vector<FeatureScatter> scatter(2);
  const double scale[] = {2.0, 4.0}, sd[] = {0.2, 0.8}, peak[] = {0.002, 0.05},
               peakSd[] = {0.0001, 0.0015};
  for (int t = 0; t < 2; ++t) {
    measured[std::size_t(t)].peakStressRatio = scale[t];
    measured[std::size_t(t)].axialStrainAtPeak = peak[t];
    scatter[std::size_t(t)].realisations = 3;
    scatter[std::size_t(t)].degreesOfFreedom = 2;
    scatter[std::size_t(t)].sd.peakStressRatio = sd[t];
    scatter[std::size_t(t)].sd.axialStrainAtPeak = peakSd[t];
  }
  poolScatter(scatter, measured);
  for (int t = 0; t < 2; ++t) {
    CHECK(scatter[std::size_t(t)].degreesOfFreedom == 4.0);
    CHECK(scatter[std::size_t(t)].sd.peakStressRatio ==
          Approx(std::sqrt(0.025) * scale[t]).epsilon(1e-12));
    CHECK(scatter[std::size_t(t)].sd.axialStrainAtPeak ==
          Approx(std::sqrt((1e-4 + 9e-4) / 2) * std::max(peak[t], 0.01)).epsilon(1e-12));
  }
  // One realisation per test: nothing to pool, nothing changed.
  std::vector<FeatureScatter> single(2);
  for (FeatureScatter& f : single) {
    f.realisations = 1;
    f.sd.peakStressRatio = 0.0;
  }
  poolScatter(single, measured);
  CHECK(single[0].degreesOfFreedom == 0.0);
  CHECK(single[1].sd.peakStressRatio == 0.0);
  CHECK_THROWS(poolScatter(single, {measured[0]}));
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
  // Welch-Satterthwaite: (0.04^2 + 0.03^2)^2 / (0.04^4 / 3) = 7.32 degrees of freedom, between
  // the closed forms of 2 (t / sqrt(2 + t^2) = 0.905 at t = 3) and the normal (0.9973).
  CHECK(d[1].confidence > 3 / std::sqrt(11.0));
  CHECK(d[1].confidence < std::erf(3 / std::sqrt(2.0)));
  CHECK(d[1].confidence ==
        Approx(studentConfidence(3.0, 0.0025 * 0.0025 / (0.0016 * 0.0016 / 3))).epsilon(1e-9));
  // The strain at the peak counts only where the measured curve has a peak: here the peak
  // stress ratio equals the critical state's (a plateau), so its confidence is 0; with a peak
  // 10 % above the critical state it is the same t = 3 as the others.
  CHECK(d[2].feature == std::string("axial_strain_at_peak"));
  CHECK(d[2].confidence == 0.0);
  CurveFeatures peaked = measured;
  peaked.peakStressRatio = 2.2;
  CHECK(discrepancies("T", peaked, noise, sim)[2].confidence == Approx(d[1].confidence));
  peaked.peakStressRatio = 2.0 * (1.0 + 0.5 * kPeakProminence);  // within the prominence
  CHECK(discrepancies("T", peaked, noise, sim)[2].confidence == 0.0);

  // With the calibrated parameters' range: only the miss beyond what they simulate counts. The
  // peak 2.15 simulated at the best, 2.05-2.2 over the parameters the calibration cannot tell
  // apart, 2.0 measured: the miss is 0.05, one standard deviation (t = 1), 2.5 % of the
  // measured; the size reported is still the best's 7.5 %. A range holding the measured value
  // leaves no miss.
  FeatureScatter ranged = sim;
  ranged.parameterRange = true;
  ranged.parameterLow = ranged.parameterHigh = sim.mean;
  ranged.parameterLow[1] = 2.05;
  ranged.parameterHigh[1] = 2.2;
  const Discrepancy within = discrepancies("T", measured, noise, ranged)[1];
  CHECK(within.relativeError == Approx(0.075));
  CHECK(within.relativeMiss == Approx(0.025));
  CHECK(within.simulatedLow == 2.05);
  CHECK(within.simulatedHigh == 2.2);
  CHECK(within.confidence ==
        Approx(studentConfidence(1.0, 0.0025 * 0.0025 / (0.0016 * 0.0016 / 3))).epsilon(1e-9));
  ranged.parameterLow[1] = 1.95;
  const Discrepancy covered = discrepancies("T", measured, noise, ranged)[1];
  CHECK(covered.relativeError == Approx(0.075));
  CHECK(covered.relativeMiss == 0.0);
  CHECK(covered.confidence == 0.0);
  // Without a range the miss is the whole error.
  CHECK(d[1].relativeMiss == d[1].relativeError);
  CHECK(d[1].simulatedLow == d[1].simulated);

  // Without measurement noise the degrees of freedom are the realisations' n - 1, and Student's
  // t has closed forms: n = 3, two-sided t / sqrt(2 + t^2); n = 2 (Cauchy), (2 / pi) atan t;
  // many realisations, the normal's erf(t / sqrt 2).
  const CurveFeatures exact;  // zero noise
  for (const std::size_t n : {std::size_t(2), std::size_t(3), std::size_t(100000000)}) {
    FeatureScatter few = sim;
    few.realisations = n;
    for (int k = 0; k < CurveFeatures::kCount; ++k)
      few.sd[k] = 0.05 / std::sqrt(1.0 + 1.0 / double(n));  // a variance of 0.05^2: t = 3
    const double expected = n == 2   ? 2.0 / M_PI * std::atan(3.0)
                            : n == 3 ? 3 / std::sqrt(11.0)
                                     : std::erf(3 / std::sqrt(2.0));
    CHECK(discrepancies("T", measured, exact, few)[1].confidence == Approx(expected).epsilon(1e-6));
  }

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

  // Profiled parameters: two samples of one interval. Offsets alone leave the slope (the least
  // confident of the fits along the interval: still > 0.999); slopes +4 and -2 at the two
  // samples cross zero two thirds of the way ((1 - w) 4 - 2 w = 0: the fit's slope is linear in
  // the interpolation weight w), where a parameter removes the trend.
  auto withSamples = [&](double slope0, double offset0, double slope1, double offset1) {
    std::vector<std::vector<Discrepancy>> rows = perTest;
    for (int t = 0; t < 6; ++t)
      for (Discrepancy& x : rows[std::size_t(t)]) {
        const double jitter = 0.001 * ((t * 7) % 3);
        x.sampleRelativeErrors = {slope0 * (porosity[t] - 0.4) + offset0 + jitter,
                                  slope1 * (porosity[t] - 0.4) + offset1 + jitter};
        x.sampleInterval = {0, 0};
      }
    return discrepancyTrends(states, rows)[2];
  };
  const DiscrepancyTrend shifted = withSamples(2.0, 0.3, 2.0, -0.2);
  CHECK(shifted.slope == Approx(2.0).epsilon(0.02));
  CHECK(shifted.confidence > 0.999);
  const DiscrepancyTrend crossing = withSamples(4.0, 0.0, -2.0, 0.0);
  CHECK(std::abs(crossing.slope) < 1e-9);
  CHECK(crossing.confidence < 0.01);
  // Samples of different intervals are not interpolated between: the least confident of the
  // best and the two samples alone (slopes 2, 4, -2, all confident).
  std::vector<std::vector<Discrepancy>> apart = perTest;
  for (int t = 0; t < 6; ++t)
    for (Discrepancy& x : apart[std::size_t(t)]) {
      x.sampleRelativeErrors = {4.0 * (porosity[t] - 0.4) + 0.001 * ((t * 7) % 3),
                                -2.0 * (porosity[t] - 0.4) + 0.001 * ((t * 7) % 3)};
      x.sampleInterval = {0, 1};
    }
  CHECK(discrepancyTrends(states, apart)[2].confidence > 0.99);
}
