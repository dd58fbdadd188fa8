// The richer observations a diagnosis reads where a test has them: the platen's tilt (a CSV
// column), the final radius profile (a CSV of its own) and the grains' rotations (a kinematics
// table), their features against closed forms, their error terms beside the curve error's, and
// their round trip through a checkpoint.
#include "../test_helpers.h"
#include "avatar/dem/diagnose/curve_features.h"
#include "avatar/dem/diagnose/discrepancy.h"
#include "avatar/dem/diagnose/observations.h"
#include "avatar/dem/diagnose/simulation_checkpoint.h"
#include "diagnose_fixtures.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>

using namespace avatar;

namespace {

// A barrel r = R (1 + b sin(pi h / H)) at `points` heights over [0, H].
RadiusProfile barrel(double b, int points = 101, double R = 0.035, double H = 0.1) {
  RadiusProfile p;
  for (int k = 0; k < points; ++k) {
    const double f = double(k) / (points - 1);
    p.height_m.push_back(f * H);
    p.radius_m.push_back(R * (1 + b * std::sin(M_PI * f)));
  }
  return p;
}

}  // namespace

TEST_CASE("radius bulging of a barrel in closed form", "[diagnose]") {
  // Means of sin(pi f): over the middle third 3 / pi, over [0, 1/6] (and [5/6, 1]) 6 / pi
  // (1 - cos(pi / 6)).
  for (const double b : {0.0, 0.04, -0.02}) {
    const double middle = 1 + b * 3 / M_PI, ends = 1 + b * 6 / M_PI * (1 - std::cos(M_PI / 6));
    CHECK(radiusBulging(barrel(b)) == Approx(middle / ends - 1).margin(1e-5));
  }
  CHECK(radiusBulging(RadiusProfile()) == 0.0);  // unobserved in a simulation: uniform
  // Normalised: the shape without the size.
  const std::vector<double> n = normalisedProfile(barrel(0.04, 101, 0.05), 61);
  const std::vector<double> m = normalisedProfile(barrel(0.04, 101, 0.02), 61);
  REQUIRE(n.size() == 61);
  for (std::size_t k = 0; k < n.size(); ++k) CHECK(n[k] == Approx(m[k]).epsilon(1e-12));
  double mean = 0;
  for (double x : n) mean += x / 61.0;
  CHECK(mean == Approx(1.0).epsilon(1e-12));
}

TEST_CASE("observation error terms join the curve error where measured", "[diagnose]") {
  test::AnalyticCurve a;
  a.maxStrain = 0.1;
  TriaxialCurves measured = a.curves();
  TriaxialCurves simulated = measured;
  CurveError plain = curveError(measured, simulated);
  CHECK(plain.combined == 0.0);
  CHECK(std::isnan(plain.platenTilt));
  CHECK(std::isnan(plain.radiusProfile));

  // A tilt rising linearly to 0.02 rad, simulated 0.004 rad more everywhere: 0.004 / 0.02.
  for (double e : measured.axialStrain) {
    measured.platenTilt_rad.push_back(0.2 * e);
    simulated.platenTilt_rad.push_back(0.2 * e + 0.004);
  }
  CurveError tilt = curveError(measured, simulated, 0.0, 1e-3);
  CHECK(tilt.platenTilt == Approx(0.2).epsilon(1e-6));
  CHECK(tilt.combined == Approx(0.2 / 3).epsilon(1e-6));
  // A simulation that cannot tilt counts as tilt 0: RMS of 0.2 e over [0, 0.1] = 0.02 / sqrt 3.
  simulated.platenTilt_rad.clear();
  CHECK(curveError(measured, simulated, 0.0, 1e-5).platenTilt ==
        Approx(1.0 / std::sqrt(3.0)).epsilon(1e-3));
  // A measured platen that hardly tilts (1e-4 rad) has its range floored at 0.01 rad.
  for (double& t : measured.platenTilt_rad) t = 1e-4;
  CHECK(curveError(measured, simulated).platenTilt == Approx(1e-4 / 0.01).epsilon(1e-9));
  measured.platenTilt_rad.clear();

  // A barrel against a uniform simulation: the RMS of the normalised barrel's deviation from 1
  // over its range; the same barrel simulated: 0.
  measured.finalRadius = barrel(0.04);
  const std::vector<double> n = normalisedProfile(measured.finalRadius);
  double sum = 0, lo = 1e9, hi = -1e9;
  for (double x : n) {
    sum += (x - 1) * (x - 1);
    lo = std::min(lo, x);
    hi = std::max(hi, x);
  }
  const CurveError profile = curveError(measured, simulated);
  CHECK(profile.radiusProfile == Approx(std::sqrt(sum / n.size()) / (hi - lo)).epsilon(1e-12));
  CHECK(profile.combined == Approx(profile.radiusProfile / 3).epsilon(1e-12));
  simulated.finalRadius = barrel(0.04, 31, 0.02, 0.3);  // another size, sampled elsewhere
  CHECK(curveError(measured, simulated).radiusProfile < 0.01);
}

TEST_CASE("observation features: final tilt, bulging, their discrepancies and a mean",
          "[diagnose]") {
  test::AnalyticCurve a;
  a.maxStrain = 0.1;
  TriaxialCurves c = a.curves();
  const CurveFeatures plain = curveFeatures(c);
  CHECK(std::isnan(plain.finalPlatenTilt_rad));
  CHECK(std::isnan(plain.radiusBulging));
  // Tilt 0.2 e: its mean over the last 20 % of [0, 0.1] is 0.2 x 0.09 = 0.018 rad.
  for (double e : c.axialStrain) c.platenTilt_rad.push_back(-0.2 * e);  // magnitudes compared
  c.finalRadius = barrel(0.04);
  const CurveFeatures f = curveFeatures(c);
  CHECK(f.finalPlatenTilt_rad == Approx(0.018).epsilon(0.01));
  CHECK(f.radiusBulging == Approx(radiusBulging(c.finalRadius)).epsilon(1e-12));
  CHECK(f.peakStressRatio == plain.peakStressRatio);

  // Compared against a simulation without them: tilt 0 and bulging 0, relative to the floors.
  FeatureScatter sim;
  sim.realisations = 2;
  sim.mean = plain;
  const CurveFeatures noise;
  const std::vector<Discrepancy> d = discrepancies("T", f, noise, sim);
  REQUIRE(d.size() == 8);  // the six of the curves, the two observed (no rotations)
  CHECK(d[6].feature == std::string("final_platen_tilt_rad"));
  CHECK(d[6].simulated == 0.0);
  CHECK(d[6].relativeError == Approx(-1.0));
  CHECK(d[6].confidence == 1.0);  // no scatter at all: any difference is certain
  CHECK(d[7].feature == std::string("radius_bulging"));
  CHECK(d[7].relativeError == Approx(-1.0));
  // A test without them has only the six curve features.
  CHECK(discrepancies("T", plain, noise, sim).size() == 6);

  // Two realisations' mean: tilts averaged, profiles at the same height fractions.
  TriaxialCurves other = c;
  for (double& t : other.platenTilt_rad) t *= 3;
  other.finalRadius = barrel(0.08, 51, 0.035, 0.2);
  const TriaxialCurves mean = meanCurves({c, other});
  REQUIRE(mean.platenTilt_rad.size() == mean.size());
  CHECK(mean.platenTilt_rad.back() == Approx(-0.4 * c.axialStrain.back()).epsilon(1e-9));
  REQUIRE(mean.finalRadius.size() == c.finalRadius.size());
  CHECK(mean.finalRadius.radius_m[50] == Approx(0.035 * (1 + 0.06)).epsilon(1e-9));
  other.finalRadius = {};
  CHECK(meanCurves({c, other}).finalRadius.size() == 0);
}

TEST_CASE("radius profiles and platen tilts read from CSV, bad ones refused", "[diagnose]") {
  const std::string dir = test::tempFolder("observations-csv");
  {
    std::ofstream out(dir + "/profile.csv");
    out << "# test=T1\nz_mm,radius_mm\n100,35.0\n0,35.0\n50,36.4\n";
  }
  const RadiusProfile p = readRadiusProfile(dir + "/profile.csv");
  REQUIRE(p.size() == 3);
  CHECK(p.height_m == std::vector<double>{0.0, 0.05, 0.1});  // sorted, in metres
  CHECK(p.radius_m[1] == Approx(0.0364));
  {
    std::ofstream out(dir + "/negative.csv");
    out << "height_m,radius_m\n0,0.035\n0.05,-0.036\n0.1,0.035\n";
  }
  CHECK_THROWS_WITH(readRadiusProfile(dir + "/negative.csv"),
                    Catch::Contains("negative.csv:3") && Catch::Contains("radius positive"));
  {
    std::ofstream out(dir + "/columns.csv");
    out << "h,r\n0,1\n1,1\n2,1\n";
  }
  CHECK_THROWS_WITH(readRadiusProfile(dir + "/columns.csv"),
                    Catch::Contains("columns.csv") && Catch::Contains("height_m"));
  {
    std::ofstream out(dir + "/short.csv");
    out << "height_m,radius_m\n0,0.035\n0.1,0.035\n";
  }
  CHECK_THROWS_WITH(readRadiusProfile(dir + "/short.csv"), Catch::Contains("at least 3"));

  {  // A measured test with the platen's tilt in degrees (its sign is the direction).
    std::ofstream out(dir + "/T1.csv");
    out << "# porosity0=0.4\naxial_strain,volumetric_strain,q_kPa,p_kPa,platen_tilt_deg\n";
    for (int i = 0; i < 12; ++i)
      out << 0.01 * i << "," << -0.001 * i << "," << 10.0 * i << "," << 100 + 10.0 * i / 3 << ","
          << -0.5 * i << "\n";
  }
  const MeasuredTest t = readMeasuredCsv(dir + "/T1.csv");
  REQUIRE(t.curves.platenTilt_rad.size() == 12);
  CHECK(t.curves.platenTilt_rad[11] == Approx(5.5 * M_PI / 180));
  {
    std::ofstream out(dir + "/T2.csv");
    out << "# porosity0=0.4\naxial_strain,volumetric_strain,q_kPa,p_kPa,platen_tilt_rad,"
           "platen_tilt_deg\n";
    for (int i = 0; i < 12; ++i)
      out << 0.01 * i << ",0," << 10.0 * i << "," << 100 + 10.0 * i / 3 << ",0,0\n";
  }
  CHECK_THROWS_WITH(readMeasuredCsv(dir + "/T2.csv"), Catch::Contains("tilt once"));
}

TEST_CASE("a checkpoint keeps a simulation's tilt and radius profile", "[diagnose]") {
  const std::string path = test::tempFolder("observations-checkpoint") + "/checkpoint.txt";
  test::AnalyticCurve a;
  a.points = 30;
  TriaxialCurves observed = a.curves();
  for (double e : observed.axialStrain) observed.platenTilt_rad.push_back(0.1 * e + 1e-17);
  observed.finalRadius = barrel(0.03, 7);
  observed.grainRotation_rad = {0.01, 0.2, 1e-9};
  TriaxialCurves flat = a.curves();
  flat.platenTilt_rad.assign(flat.size(), 0.0);  // a platen that never tilted
  const TestSimulator simulate = [&](const ModelSettings& m, const TestCondition&, uint32_t) {
    return m.platenTilts ? observed : flat;
  };
  ModelSettings tilting;
  tilting.form = "membrane";
  tilting.platenTilts = true;
  TestCondition t;
  t.id = "T";
  {
    SimulationCheckpoint checkpoint(path, "observations");
    checkpoint.wrap(simulate)(tilting, t, 1);
    checkpoint.wrap(simulate)(ModelSettings(), t, 1);
  }
  SimulationCheckpoint again(path, "observations");
  REQUIRE(again.recorded() == 2);
  const TestSimulator never = [](const ModelSettings&, const TestCondition&, uint32_t) {
    FAIL("replayed runs are not simulated");
    return TriaxialCurves();
  };
  const TriaxialCurves back = again.wrap(never)(tilting, t, 1);
  CHECK(back.platenTilt_rad == observed.platenTilt_rad);  // to the bit
  CHECK(back.finalRadius.height_m == observed.finalRadius.height_m);
  CHECK(back.finalRadius.radius_m == observed.finalRadius.radius_m);
  CHECK(back.grainRotation_rad == observed.grainRotation_rad);
  // Tilt 0 throughout is not written: replayed as no tilt, which compares as tilt 0.
  CHECK(again.wrap(never)(ModelSettings(), t, 1).platenTilt_rad.empty());
  {
    std::ofstream cut(path, std::ios::app);
    cut << "sim form=x 1 0x0p+0 0x0p+0 0x1p+0 0x0p+0 0x1p+0 bend 0x0p+0\n";
  }
  CHECK_THROWS_WITH(SimulationCheckpoint(path, "observations"),
                    Catch::Contains("unknown observation") && Catch::Contains("bend"));
}

TEST_CASE("grain rotations: read from a kinematics table, compared by their deciles",
          "[diagnose]") {
  const std::string dir = test::tempFolder("observations-rotations");
  {  // avatar track's columns; one grain did not converge
    std::ofstream out(dir + "/kinematics.csv");
    out << "id,id_b,tx_m,ty_m,tz_m,rotx_rad,roty_rad,rotz_rad,converged\n";
    for (int g = 0; g < 7; ++g)
      out << g << "," << g << ",0,0,0," << 0.03 * g << "," << 0.04 * g << ",0," << (g != 3) << "\n";
  }
  const std::vector<double> r = readGrainRotations(dir + "/kinematics.csv");
  REQUIRE(r.size() == 6);
  CHECK(r[5] == Approx(0.05 * 6));  // |(0.18, 0.24, 0)|
  {
    std::ofstream out(dir + "/few.csv");
    out << "rotx_rad,roty_rad,rotz_rad\n0,0,0.1\n0,0,0.2\n";
  }
  CHECK_THROWS_WITH(readGrainRotations(dir + "/few.csv"), Catch::Contains("at least 5"));
  {
    std::ofstream out(dir + "/angles.csv");
    out << "id,angle_deg\n1,3\n";
  }
  CHECK_THROWS_WITH(readGrainRotations(dir + "/angles.csv"),
                    Catch::Contains("angles.csv") && Catch::Contains("rotx_rad"));

  // Quantiles linear between order statistics: 0..100 in steps of 1.
  std::vector<double> m;
  for (int k = 100; k >= 0; --k) m.push_back(0.001 * k);
  CHECK(quantile(m, 0.5) == Approx(0.05));
  CHECK(quantile(m, 0.25) == Approx(0.025));
  CHECK(quantile({1.0, 2.0}, 0.75) == Approx(1.75));
  // Every grain 0.01 rad more: each decile 0.01 more, over the measured 10-90 % range 0.08.
  std::vector<double> s = m;
  for (double& a : s) a += 0.01;
  CHECK(grainRotationError(m, s) == Approx(0.01 / 0.08).epsilon(1e-9));
  CHECK(std::isnan(grainRotationError(m, {})));  // a simulator without them: left out

  // In the curve error, the features and the discrepancies.
  test::AnalyticCurve a;
  a.maxStrain = 0.1;
  TriaxialCurves measured = a.curves(), simulated = a.curves();
  measured.grainRotation_rad = m;
  simulated.grainRotation_rad = s;
  const CurveError e = curveError(measured, simulated);
  CHECK(e.grainRotation == Approx(0.125).epsilon(1e-9));
  CHECK(e.combined == Approx(0.125 / 3).epsilon(1e-9));
  const CurveFeatures f = curveFeatures(measured);
  CHECK(f.medianGrainRotation_rad == Approx(0.05));
  FeatureScatter sim;
  sim.realisations = 2;
  sim.mean = curveFeatures(simulated);
  const std::vector<Discrepancy> d = discrepancies("T", f, CurveFeatures(), sim);
  REQUIRE(d.size() == 7);
  CHECK(d[6].feature == std::string("median_grain_rotation_rad"));
  CHECK(d[6].relativeError == Approx(0.2));  // 0.01 over 0.05
  // A simulation without rotations is not compared on them (not "no rotation").
  sim.mean = curveFeatures(a.curves());
  CHECK(discrepancies("T", f, CurveFeatures(), sim).size() == 6);
  // The measured median's own scatter, from the grains sampled: for n log-normal angles (sigma
  // s) about a median M, asymptotically M s sqrt(2 pi) / (2 sqrt n).
  std::mt19937 rng(5);
  std::normal_distribution<double> logNormal(0.0, 0.5);
  measured.grainRotation_rad.clear();
  for (int g = 0; g < 400; ++g)
    measured.grainRotation_rad.push_back(0.1 * std::exp(logNormal(rng)));
  CHECK(featureNoise(measured, FeatureOptions(), 400).medianGrainRotation_rad ==
        Approx(0.1 * 0.5 * std::sqrt(2 * M_PI) / (2 * 20)).epsilon(0.25));
  // Realisations pooled: the mean curve holds both's grains.
  CHECK(meanCurves({measured, simulated}).grainRotation_rad.size() == 400 + m.size());
}
