// The diagnosis logic on a simulator whose mechanisms leave known signatures (analytic curves,
// microseconds per run): data made with a hidden mechanism and noise must be diagnosed with that
// mechanism and a prediction error cut at least in half; data made by the baseline give `none`.
// (The same logic on LS-DEM runs is what `avatar diagnose` does; its cost keeps it out of the
// suite.)
#include "../test_helpers.h"
#include "avatar/dem/diagnose/diagnosis.h"
#include "avatar/dem/diagnose/diagnosis_figures.h"
#include "avatar/dem/diagnose/simulation_checkpoint.h"
#include "diagnose_fixtures.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <tuple>

using namespace avatar;

namespace {

// A model's curve for a test: friction sets the peak and critical stress ratios, density adds to
// the peak and the dilatancy, the contact stiffness over the pressure sets the strain to the peak
// (Hertz: a stiffness growing as p^(1/3)), rolling resistance raises the peak and the dilatancy.
// The boundary forms leave the signatures the registry gives them: a membrane cylinder (against
// the periodic cell's homogeneous strain) peaks 8 % lower, softens over a longer strain and
// dilates 20 % less (bulging); a platen free to tilt peaks earlier and softens sooner and
// further as one shear band takes the strain, which dilates 35 % less overall. Irregular grains
// (particle_shape) interlock: strength beyond what any friction gives spheres, as measured on
// LS-DEM (100 grains, the irregular ones all of D50, 100 kPa, friction 0.5, one relative
// density: spheres peak at 2.70 and end at 2.32 and +3.5 %, irregular avatars at 5.93, 4.85 and
// +6.9 %); here +1.5 on the critical stress ratio, +1.5 to +2.1 (densest) on the peak and more
// dilatancy. Realisations differ by 1 % in the peak.
TriaxialCurves analyticSimulation(const ModelSettings& s, const TestCondition& c, uint32_t seed) {
  if (s.form == "rigid") throw UnsupportedModel("the analytic simulator has no rigid walls");
  const double density = (0.46 - c.porosity0) / 0.1, mu = s.contact.friction;
  const double rolling = s.contact.rollingFriction;
  const double stiffness = s.contact.normalLaw == "hertz" ? s.contact.youngModulus_Pa * 1e-6 *
                                                                std::cbrt(c.cellPressure_Pa / 1e5)
                                                          : s.contact.normalStiffness_N_m;
  std::mt19937 rng(seed * 7919u + uint32_t(c.cellPressure_Pa));
  std::normal_distribution<double> n(0.0, 0.01);
  test::AnalyticCurve a;
  a.sigma3_Pa = c.cellPressure_Pa;
  a.maxStrain = c.maxAxialStrain;
  a.points = 300;
  a.criticalRatio = 1 + 1.8 * mu;
  a.peakRatio =
      (a.criticalRatio + (0.6 + 0.8 * density) * mu + 3 * rolling * (1 + density)) * (1 + n(rng));
  a.peakStrain = 0.01 + 0.04 * (c.cellPressure_Pa / 1e5) * (3e4 / stiffness);
  a.dilatancyStrain = 1.2 * a.peakStrain;
  a.dilatancyPeak = 0.3 + 0.5 * density + 2 * rolling;
  if (s.shape == "irregular") {
    a.criticalRatio += 1.5;
    a.peakRatio += 1.5 + 0.6 * density;
    a.dilatancyPeak += 0.25;
  }
  if (s.form == "membrane" && !s.platenTilts) {
    a.peakRatio = 1 + 0.92 * (a.peakRatio - 1);
    a.decay *= 1.6;
    a.dilatancyPeak *= 0.8;
  } else if (s.form == "membrane") {
    a.peakStrain *= 0.75;
    a.dilatancyStrain = 1.2 * a.peakStrain;
    a.decay *= 0.5;
    a.criticalRatio = 1 + 0.9 * (a.criticalRatio - 1);
    a.dilatancyPeak *= 0.65;
  }
  return a.curves();
}

// The same simulator without its boundary forms, as a grain-scale code without a cylinder.
TriaxialCurves periodicOnlySimulation(const ModelSettings& s, const TestCondition& c,
                                      uint32_t seed) {
  if (s.form != "periodic") throw UnsupportedModel("the analytic simulator has no boundaries");
  return analyticSimulation(s, c, seed);
}

// The boundary forms with the observations each leaves, and here with the same curves (the
// tilting platen's are the membrane's): curves alone cannot tell them apart. The membrane
// bulges the specimen by 4 % (r = R (1 + b sin(pi h / H))) and its platen stays level; the
// tilting platen bulges it by 1.5 % and tilts from 2 % axial strain to 0.03 rad at the end.
TriaxialCurves observedBoundarySimulation(const ModelSettings& s, const TestCondition& c,
                                          uint32_t seed) {
  ModelSettings membraneCurves = s;
  membraneCurves.platenTilts = false;
  TriaxialCurves curves = analyticSimulation(membraneCurves, c, seed);
  if (s.form != "membrane") return curves;  // the periodic cell: no platen, no radius
  const double bulge = s.platenTilts ? 0.015 : 0.04;
  for (int k = 0; k <= 20; ++k) {
    curves.finalRadius.height_m.push_back(0.1 * k / 20);
    curves.finalRadius.radius_m.push_back(0.035 * (1 + bulge * std::sin(M_PI * k / 20)));
  }
  for (double e : curves.axialStrain)
    curves.platenTilt_rad.push_back(
        s.platenTilts ? 0.03 * std::max(0.0, e - 0.02) / (c.maxAxialStrain - 0.02) : 0.0);
  return curves;
}

// The analytic curves with the grains' rotations over the test beside them: 200 grains whose
// angles are log-normal (sigma 0.5) about a median of 0.1 rad x (strain range / 0.2), held back
// by rolling resistance (x (1 - 2.5 mu_r): what it is for) and a little by interlocking
// irregular grains (x 0.85).
TriaxialCurves rotatingGrainsSimulation(const ModelSettings& s, const TestCondition& c,
                                        uint32_t seed) {
  TriaxialCurves curves = analyticSimulation(s, c, seed);
  double median = 0.1 * (c.maxAxialStrain / 0.2) * (1 - 2.5 * s.contact.rollingFriction);
  if (s.shape == "irregular") median *= 0.85;
  std::mt19937 rng(seed * 104729u + uint32_t(c.cellPressure_Pa));
  std::normal_distribution<double> n(0.0, 0.5);
  for (int g = 0; g < 200; ++g) curves.grainRotation_rad.push_back(median * std::exp(n(rng)));
  return curves;
}

std::vector<MeasuredTest> measuredWith(const ModelSettings& hidden,
                                       const TestSimulator& simulate = analyticSimulation) {
  std::vector<MeasuredTest> tests;
  for (double porosity : {0.37, 0.40, 0.43})
    for (double pressure : {5e4, 2e5}) {
      TestCondition c;
      c.id = "T" + std::to_string(tests.size() + 1);
      c.porosity0 = porosity;
      c.cellPressure_Pa = pressure;
      c.maxAxialStrain = 0.2;
      // Measurement noise on top.
      MeasuredTest t = simulatedMeasurement(c.id, porosity, pressure,
                                            simulate(hidden, c, 1000 + uint32_t(tests.size())),
                                            uint32_t(tests.size()) + 17);
      // The tilt as measured: 2e-4 rad of noise (the profile is imaged, taken as exact).
      std::mt19937 rng(uint32_t(tests.size()) + 91);
      std::normal_distribution<double> tiltNoise(0.0, 2e-4);
      for (double& a : t.curves.platenTilt_rad) a = std::abs(a + tiltNoise(rng));
      tests.push_back(t);
    }
  return tests;
}

DiagnosisOptions options() {
  DiagnosisOptions o;
  o.candidates = {"hertz", "rolling_resistance", "membrane", "platen_rotation", "particle_shape"};
  o.realisations = 2;
  return o;
}

}  // namespace

TEST_CASE("diagnosis finds a hidden rolling resistance", "[diagnose]") {
  ModelSettings hidden = findModel("rolling_resistance").settings({3e4, 0.45, 0.12});
  const Diagnosis d = diagnose(measuredWith(hidden), analyticSimulation, options());
  INFO(d.summary << "baseline prediction " << d.baseline.predictionError);
  CHECK(d.cause == "rolling_resistance");
  const ModelFit& rolling = d.candidates[1];
  REQUIRE(rolling.id == "rolling_resistance");
  CHECK(rolling.predictionError < 0.5 * d.baseline.predictionError);
  CHECK(rolling.significant);
  // The friction found again (0.51 with one GP length scale for all three parameters).
  CHECK(rolling.parameters[1] == Approx(0.45).margin(0.03));
  // Nested in the baseline, its search starts from the baseline's optimum: it fits the
  // calibration tests at least as well.
  CHECK(rolling.calibrationError <= d.baseline.calibrationError);
  CHECK(d.simulations > 0);
}

TEST_CASE("boundary mechanisms a simulator cannot run are reported, not chosen", "[diagnose]") {
  ModelSettings hidden = findModel("rolling_resistance").settings({3e4, 0.45, 0.12});
  const Diagnosis d = diagnose(measuredWith(hidden), periodicOnlySimulation, options());
  INFO(d.summary);
  CHECK(d.cause == "rolling_resistance");
  REQUIRE(d.candidates[2].id == "membrane");
  CHECK(std::isnan(d.candidates[2].predictionError));
  CHECK(std::isnan(d.candidates[3].predictionError));
  CHECK_FALSE(d.candidates[3].significant);
}

TEST_CASE("a setup error below a candidate's run ends the diagnosis, it is not a skipped model",
          "[diagnose]") {
  ModelSettings hidden = findModel("rolling_resistance").settings({3e4, 0.45, 0.12});
  DiagnosisOptions o = options();
  o.candidates = {"hertz", "rolling_resistance"};
  // Hertz runs hit an argument error deep in the simulation (as a non-positive time step
  // would): before UnsupportedModel the candidate was skipped as "cannot run" and the
  // diagnosis went on to name another cause.
  const TestSimulator broken = [](const ModelSettings& m, const TestCondition& c, uint32_t seed) {
    if (m.contact.normalLaw == "hertz")
      throw std::invalid_argument("simulation: the time step must be positive");
    return analyticSimulation(m, c, seed);
  };
  CHECK_THROWS_WITH(diagnose(measuredWith(hidden), broken, o),
                    Catch::Contains("time step must be positive"));
  // The same candidate refused as a model the simulator cannot run: reported, not chosen.
  const TestSimulator noHertz = [](const ModelSettings& m, const TestCondition& c, uint32_t seed) {
    if (m.contact.normalLaw == "hertz") throw UnsupportedModel("no Hertz law here");
    return analyticSimulation(m, c, seed);
  };
  const Diagnosis d = diagnose(measuredWith(hidden), noHertz, o);
  INFO(d.summary);
  REQUIRE(d.candidates[0].id == "hertz");
  CHECK(std::isnan(d.candidates[0].predictionError));
  CHECK(d.cause == "rolling_resistance");
}

// The boundary mechanisms hidden in turn: the baseline's periodic cell cannot lower the dilatancy
// (no parameter of it does), each boundary candidate runs the cylinder with the baseline's two
// parameters, and the other boundary form fits only part of the signature.
TEST_CASE("diagnosis finds a hidden flexible membrane and a hidden tilting platen", "[diagnose]") {
  // candidates[2] is the membrane, [3] the platen (options()).
  for (const auto& [id, own, other] :
       {std::tuple<const char*, std::size_t, std::size_t>{"membrane", 2, 3},
        {"platen_rotation", 3, 2}}) {
    const ModelSettings hidden = findModel(id).settings({3e4, 0.5});
    const Diagnosis d = diagnose(measuredWith(hidden), analyticSimulation, options());
    INFO("hidden " << id << ": " << d.summary << "baseline prediction "
                   << d.baseline.predictionError << " membrane " << d.candidates[2].predictionError
                   << " platen " << d.candidates[3].predictionError);
    CHECK(d.cause == id);
    REQUIRE(d.candidates[own].id == id);
    CHECK(d.candidates[own].predictionError < 0.5 * d.baseline.predictionError);
    CHECK(d.candidates[own].predictionError < d.candidates[other].predictionError);
    CHECK(d.candidates[own].parameters[1] == Approx(0.5).margin(0.05));  // friction found again
  }
}

// Where the curves of two candidates agree, what else the test observed decides: the platen's
// tilt and the final radius profile (here the two boundary forms' curves are the same).
TEST_CASE("richer observations tell a membrane from a tilting platen whose curves agree",
          "[diagnose]") {
  DiagnosisOptions o = options();
  o.candidates = {"membrane", "platen_rotation"};
  for (const auto& [id, own, other] :
       {std::tuple<const char*, std::size_t, std::size_t>{"platen_rotation", 1, 0},
        {"membrane", 0, 1}}) {
    const ModelSettings hidden = findModel(id).settings({3e4, 0.5});
    const std::vector<MeasuredTest> tests = measuredWith(hidden, observedBoundarySimulation);
    // The curves alone: the two candidates are one model to the diagnosis.
    std::vector<MeasuredTest> curvesOnly = tests;
    for (MeasuredTest& t : curvesOnly) {
      t.curves.platenTilt_rad.clear();
      t.curves.finalRadius = {};
    }
    const Diagnosis blind = diagnose(curvesOnly, observedBoundarySimulation, o);
    CHECK(blind.candidates[0].predictionError == blind.candidates[1].predictionError);
    CHECK(blind.cause == "membrane");  // a tie goes to the first listed: wrong for the platen

    const Diagnosis d = diagnose(tests, observedBoundarySimulation, o);
    INFO("hidden " << id << ": " << d.summary << "baseline prediction "
                   << d.baseline.predictionError << " membrane " << d.candidates[0].predictionError
                   << " platen " << d.candidates[1].predictionError << "; curves alone "
                   << blind.baseline.predictionError << " -> "
                   << blind.candidates[0].predictionError);
    CHECK(d.cause == id);
    CHECK(d.candidates[own].predictionError < 0.5 * d.baseline.predictionError);
    CHECK(d.candidates[own].predictionError < 0.5 * d.candidates[other].predictionError);
    CHECK(d.candidates[own].parameters[1] == Approx(0.5).margin(0.05));  // friction found again
    // The baseline's periodic cell shows neither: its discrepancies say so on every test.
    std::size_t tilts = 0, bulges = 0;
    for (const Discrepancy& x : d.discrepancies) {
      if (x.feature == "final_platen_tilt_rad" && std::string(id) == "platen_rotation") {
        CHECK(x.simulated == 0.0);
        CHECK(x.measured == Approx(0.03 * 0.9).margin(0.002));  // the mean over the last 20 %
        CHECK(x.confidence > 0.99);
        ++tilts;
      }
      if (x.feature == "radius_bulging") {
        CHECK(x.relativeError == Approx(-1.0));
        ++bulges;
      }
    }
    CHECK(tilts == (std::string(id) == "platen_rotation" ? 6u : 0u));
    CHECK(bulges == 6);
    // The figures: the observations' own beside the curves', for the tests that have them.
    const std::string dir = test::tempFolder(std::string("observation-figures-") + id);
    writeDiagnosisFigures(dir, tests, d);
    std::filesystem::create_directories(dir + "/blind");
    writeDiagnosisFigures(dir + "/blind", curvesOnly, blind);
    for (const char* figure : {"stress_ratio", "platen_tilt", "radius_profile"}) {
      CHECK(std::filesystem::file_size(dir + "/T1_" + figure + ".png") > 1000);
      CHECK(std::filesystem::exists(dir + "/blind/T1_" + figure + ".png") ==
            (std::string(figure) == "stress_ratio"));
    }
  }
}

TEST_CASE("tracked grain rotations: the baseline's grains turn too much, rolling resistance named",
          "[diagnose]") {
  const ModelSettings hidden = findModel("rolling_resistance").settings({3e4, 0.45, 0.12});
  const Diagnosis d =
      diagnose(measuredWith(hidden, rotatingGrainsSimulation), rotatingGrainsSimulation, options());
  const ModelFit& rolling = d.candidates[1];
  INFO(d.summary << "baseline prediction " << d.baseline.predictionError << " rolling "
                 << rolling.predictionError << " shape " << d.candidates[4].predictionError);
  CHECK(d.cause == "rolling_resistance");
  CHECK(rolling.predictionError < 0.5 * d.baseline.predictionError);
  CHECK(rolling.parameters[2] == Approx(0.12).margin(0.03));  // mu_r found again
  // The baseline's grains turn 1 / (1 - 0.3) - 1 = 43 % more than the measured ones: on
  // average over the tests, and beyond the scatter of 200 grains (the median's about 4.4 %
  // per set) on each.
  std::size_t compared = 0;
  double mean = 0.0;
  for (const Discrepancy& x : d.discrepancies)
    if (x.feature == "median_grain_rotation_rad") {
      INFO(x.test << ": measured " << x.measured << ", simulated " << x.simulated);
      CHECK(x.relativeError > 0.2);
      CHECK(x.confidence > 0.95);
      mean += x.relativeError / 6;
      ++compared;
    }
  CHECK(compared == 6);
  CHECK(mean == Approx(0.43).margin(0.08));
}

// Calibrated on a narrow band of densities, a cause must also gain on the predicted tests within
// that band: the Karlsruhe dense calibration set named a boundary candidate that gained only on
// the loose tests, where the baseline's dense calibration extrapolated.
TEST_CASE("a cause from a narrow calibration set must gain where nothing extrapolates",
          "[diagnose]") {
  const ModelSettings hidden = findModel("membrane").settings({3e4, 0.5});
  const std::vector<MeasuredTest> tests = measuredWith(hidden);
  DiagnosisOptions o = options();
  o.candidates = {"membrane"};
  o.calibrationTests = {"T1"};  // porosity 0.37 of 0.37-0.43: T2 (0.37, 200 kPa) interpolates
  const Diagnosis real = diagnose(tests, analyticSimulation, o);
  INFO(real.summary);
  CHECK(real.cause == "membrane");  // it gains on T2 too
  CHECK_FALSE(real.candidates[0].gainsOnlyWhereExtrapolated);
  // The same candidate, its cylinder off on the one interpolated test (a stress ratio 2.5 high):
  // it gains as much elsewhere, but not there.
  const TestSimulator offThere = [](const ModelSettings& m, const TestCondition& c, uint32_t seed) {
    TriaxialCurves curves = analyticSimulation(m, c, seed);
    if (m.form == "membrane" && c.id == "T2")
      for (double& r : curves.stressRatio) r += 2.5;
    return curves;
  };
  const Diagnosis extrapolated = diagnose(tests, offThere, o);
  INFO(extrapolated.summary);
  const ModelFit& f = extrapolated.candidates[0];
  INFO("T2: baseline " << extrapolated.baseline.testErrors[1] << ", membrane " << f.testErrors[1]);
  CHECK(f.gain > 0.3);
  CHECK(f.gainsOnlyWhereExtrapolated);
  CHECK_FALSE(f.significant);
  CHECK(extrapolated.cause == "unexplained");
  CHECK(extrapolated.summary.find("not on the predicted tests within the calibration set's "
                                  "densities (1): not named") != std::string::npos);
}

TEST_CASE("diagnosis finds hidden irregular particle shape", "[diagnose]") {
  ModelSettings hidden = findModel("particle_shape").settings({3e4, 0.45});
  const Diagnosis d = diagnose(measuredWith(hidden), analyticSimulation, options());
  const ModelFit& shape = d.candidates[4];
  REQUIRE(shape.id == "particle_shape");
  INFO(d.summary << "baseline prediction " << d.baseline.predictionError << " shape "
                 << shape.predictionError << " rolling " << d.candidates[1].predictionError);
  CHECK(d.cause == "particle_shape");
  CHECK(shape.predictionError < 0.5 * d.baseline.predictionError);
  CHECK(shape.parameters[1] == Approx(0.45).margin(0.05));  // friction found again
  // Rolling resistance raises the peak too, but not the critical state: it gains less.
  CHECK(d.candidates[1].predictionError > shape.predictionError);
}

TEST_CASE("diagnosis finds a hidden Hertzian stiffness", "[diagnose]") {
  ModelSettings hidden = findModel("hertz").settings({3e10, 0.5});
  const Diagnosis d = diagnose(measuredWith(hidden), analyticSimulation, options());
  INFO(d.summary << "baseline prediction " << d.baseline.predictionError << " hertz "
                 << d.candidates[0].predictionError);
  CHECK(d.cause == "hertz");
  CHECK(d.candidates[0].predictionError < 0.5 * d.baseline.predictionError);
}

TEST_CASE("diagnosis of baseline data: none, and report.json", "[diagnose]") {
  ModelSettings hidden = findModel("baseline").settings({3e4, 0.5});
  const Diagnosis d = diagnose(measuredWith(hidden), analyticSimulation, options());
  INFO(d.summary << "baseline prediction " << d.baseline.predictionError);
  CHECK(d.cause == "none");
  CHECK(d.baseline.parameters[1] == Approx(0.5).margin(0.05));  // friction found again
  // The spread calibration set spans the densities; two tests of one porosity do not.
  CHECK(d.summary.find("extrapolate in density") == std::string::npos);
  DiagnosisOptions narrow = options();
  narrow.candidates = {};
  narrow.calibrationTests = {"T1", "T2"};  // both at porosity 0.37 of 0.37-0.43
  const Diagnosis n = diagnose(measuredWith(hidden), analyticSimulation, narrow);
  CHECK(n.summary.find("span porosity 0.37-0.37 of the tests' 0.37-0.43") != std::string::npos);

  const std::string dir = test::tempFolder("diagnosis");
  writeDiagnosisJson(dir + "/report.json", d);
  std::ifstream in(dir + "/report.json");
  std::stringstream text;
  text << in.rdbuf();
  CHECK(text.str().find("\"cause\": \"none\"") != std::string::npos);
  CHECK(text.str().find("\"friction\":") != std::string::npos);
  CHECK(text.str().find("\"significant\": false") != std::string::npos);
  CHECK(text.str().find("\"drop_standard_error\":") != std::string::npos);
  CHECK_THROWS_WITH(diagnose(measuredWith(hidden), analyticSimulation,
                             [] {
                               DiagnosisOptions o;
                               o.calibrationTests = {"T9"};
                               return o;
                             }()),
                    Catch::Contains("T9"));
}

// The stiffness leaves no trace on tests below 100 kPa (the strain to the peak there is
// fixed), so a calibration on those alone cannot find it, and the tests above mispredict by
// however far the optimiser's choice lies from the truth.
TriaxialCurves stiffnessUnseenAtLowPressure(const ModelSettings& s, const TestCondition& c,
                                            uint32_t seed) {
  ModelSettings seen = s;
  if (c.cellPressure_Pa < 1e5) seen.contact.normalStiffness_N_m = 3e4;
  return analyticSimulation(seen, c, seed);
}

TEST_CASE("a parameter the calibration tests leave free is uncertainty, not discrepancy",
          "[diagnose]") {
  const ModelSettings hidden = findModel("baseline").settings({3e4, 0.5});
  const std::vector<MeasuredTest> tests = measuredWith(hidden, stiffnessUnseenAtLowPressure);
  DiagnosisOptions o = options();
  o.candidates = {};
  o.calibrationTests = {"T1", "T3", "T5"};  // 50 kPa; T2, T4, T6 at 200 kPa predicted
  o.profiledParameters = 0;
  const Diagnosis blind = diagnose(tests, stiffnessUnseenAtLowPressure, o);
  o.profiledParameters = 1;
  const Diagnosis d = diagnose(tests, stiffnessUnseenAtLowPressure, o);
  INFO(blind.summary << "\n" << d.summary);
  // Friction, seen by every test, is found; the stiffness is where the optimiser left it.
  CHECK(d.baseline.parameters[1] == Approx(0.5).margin(0.05));
  CHECK(d.baseline.parameters == blind.baseline.parameters);
  // Without the parameters' share the optimiser's chance is a model error: the 200 kPa tests'
  // strain at the peak and dilatancy missed at confidence 1, cause `unexplained`.
  CHECK(blind.cause == "unexplained");
  CHECK(blind.baseline.parameterIntervals.empty());
  // Profiled, the stiffness is found free over its whole box (2e3-2e5 N/m), and every miss on
  // the predicted tests lies within what it simulates there, or beyond by under 10 %: `none`.
  CHECK(d.cause == "none");
  REQUIRE(d.baseline.parameterIntervals.size() == 1);
  const IndifferenceInterval& stiffness = d.baseline.parameterIntervals[0];
  CHECK(stiffness.axis == 0);
  CHECK(stiffness.lowerEnd[0] < 3e3);
  CHECK(stiffness.upperEnd[0] > 1.5e5);
  CHECK(d.summary.find("do not tell normal_stiffness_N_m") != std::string::npos);
  // Its samples' runs: every test and realisation once per sample.
  CHECK(d.simulations - blind.simulations == stiffness.samples.size() * tests.size() * 2);
  bool rangeOnPredicted = false;
  for (const Discrepancy& x : d.discrepancies) {
    const bool calibrated = x.test == "T1" || x.test == "T3" || x.test == "T5";
    if (calibrated) {
      // The 50 kPa tests do not see the stiffness: no range, the miss is the error.
      CHECK(x.simulatedLow == Approx(x.simulated));
      CHECK(x.simulatedHigh == Approx(x.simulated));
      CHECK(x.relativeMiss == Approx(x.relativeError));
    } else if (x.feature == "axial_strain_at_peak") {
      rangeOnPredicted = true;
      CHECK(x.simulatedLow < x.measured);  // the measured strain at the peak within the range
      CHECK(x.simulatedHigh > x.measured);
      CHECK(std::abs(x.relativeError) > 1.0);  // the best's miss: over 100 %
      CHECK(x.relativeMiss == 0.0);
    }
    CHECK(!(x.confidence > 0.95 && std::abs(x.relativeMiss) > 0.1));
  }
  CHECK(rangeOnPredicted);
  // The trends too: the best's strain at the peak is right at 50 kPa and over 100 % off at
  // 200 kPa, a trend with pressure; a stiffness the calibration cannot tell from the best
  // removes it: along its interval the slope changes sign, and that (confidence ~0, from 1
  // unprofiled) is reported.
  auto trendOf = [](const Diagnosis& x, const std::string& feature) {
    for (const DiscrepancyTrend& t : x.trends)
      if (t.feature == feature && t.variable == "pressure") return t;
    FAIL("no pressure trend of " << feature);
    return DiscrepancyTrend{};
  };
  for (const std::string feature : {"axial_strain_at_peak", "max_dilatancy_rate"}) {
    INFO(feature << ": blind " << trendOf(blind, feature).confidence << " profiled "
                 << trendOf(d, feature).confidence);
    CHECK(trendOf(blind, feature).confidence > 0.95);
    CHECK(trendOf(d, feature).confidence < 0.95);
  }
  const std::string dir = test::tempFolder("diagnosis-parameter-range");
  writeDiagnosisJson(dir + "/report.json", d);
  std::ifstream in(dir + "/report.json");
  std::stringstream text;
  text << in.rdbuf();
  CHECK(text.str().find("\"parameter_intervals\": [{\"param\": \"normal_stiffness_N_m\"") !=
        std::string::npos);
  CHECK(text.str().find("\"relative_miss\":") != std::string::npos);
  CHECK(text.str().find("\"simulated_range\": [") != std::string::npos);
}

TEST_CASE("the gain's standard error is paired over the realisations (common seeds)",
          "[diagnose]") {
  // Two predicted tests (positions 1 and 2; 0 is a calibration test), two realisations each:
  // the leave-one-out errors are each single realisation's.
  ModelFit baseline, candidate;
  baseline.testLeaveOneOutErrors = {{9.0, 9.0}, {0.30, 0.20}, {0.50, 0.40}};
  candidate.testLeaveOneOutErrors = {{1.0, 1.0}, {0.12, 0.04}, {0.20, 0.10}};
  // Differences 0.18 / 0.16 and 0.30 / 0.30: jackknife variances (m - 1) / m sum (d - mean)^2 =
  // 0.5 (0.01^2 + 0.01^2) = 1e-4 and 0; SE = sqrt(1e-4 + 0) / 2 tests.
  CHECK(dropStandardError(baseline, candidate, {1, 2}) == Approx(0.005).epsilon(1e-12));
  // Unpaired, the same lists would give 0.5 (0.05^2 + 0.05^2) = 2.5e-3 from the baseline and
  // 1.6e-3 + 2.5e-3 from the candidate: the scatter they share is what the pairing removes.
  // A test whose lists differ in length (a failed run on one side) is added unpaired.
  candidate.testLeaveOneOutErrors[2] = {0.15};
  CHECK(dropStandardError(baseline, candidate, {1, 2}) ==
        Approx(std::sqrt(1e-4 + 2.5e-3) / 2.0).epsilon(1e-9));
  CHECK(dropStandardError(baseline, candidate, {}) == 0.0);
}

TEST_CASE("the features compared are the realisations' mean curve's, not each noisy cell's",
          "[diagnose]") {
  // Each realisation's volumetric strain carries a wiggle of opposite sign in seeds 1 and 2
  // (amplitude 1e-3, period 4 % strain: +-0.16 on the dilatancy rate), which their mean curve
  // cancels. Each cell's largest dilatancy rate runs high either way, so the mean of each cell's
  // maximum overstated the baseline's against smooth data (the LS-DEM control: 0.28 against
  // 0.028 measured) and a correct baseline was flagged.
  const ModelSettings hidden = findModel("baseline").settings({3e4, 0.5});
  const TestSimulator wiggly = [](const ModelSettings& m, const TestCondition& c, uint32_t seed) {
    TriaxialCurves curves = analyticSimulation(m, c, seed);
    const double sign = seed % 2 == 1 ? 1.0 : -1.0;
    for (std::size_t i = 0; i < curves.size(); ++i)
      curves.volumetricStrain[i] +=
          sign * 1e-3 * std::sin(2.0 * M_PI * curves.axialStrain[i] / 0.04);
    return curves;
  };
  const Diagnosis d = diagnose(measuredWith(hidden), wiggly, options());
  INFO(d.summary);
  std::size_t compared = 0;
  for (const Discrepancy& x : d.discrepancies)
    if (x.feature == "max_dilatancy_rate") {
      INFO(x.test << ": measured " << x.measured << ", simulated " << x.simulated);
      CHECK(std::abs(x.relativeError) < 0.1);  // each cell's own: 13-24 % high
      ++compared;
    }
  CHECK(compared == 6);
  CHECK(d.cause == "none");
}

namespace {
struct Killed {};  ///< a kill, as opposed to a run that fails
}  // namespace

TEST_CASE("a diagnosis killed part way resumes from its checkpoint to the same report",
          "[diagnose]") {
  const ModelSettings hidden = findModel("rolling_resistance").settings({3e4, 0.45, 0.12});
  const std::vector<MeasuredTest> tests = measuredWith(hidden);
  DiagnosisOptions o = options();
  o.candidates = {"hertz", "rolling_resistance"};
  const Diagnosis whole = diagnose(tests, analyticSimulation, o);
  REQUIRE(whole.simulations > 100);

  const std::string folder = test::tempFolder("checkpoint"), path = folder + "/checkpoint.txt";
  // Behind a checkpoint a diagnosis repeats no simulation (the calibrated parameters' runs on
  // the calibration tests are already recorded), and reports the same.
  SimulationCheckpoint memo(folder + "/memo.txt", "analytic simulator");
  const Diagnosis memoised = diagnose(tests, memo.wrap(analyticSimulation), o);
  const std::size_t distinct = memo.recorded();
  CHECK(distinct + memo.replayed() == whole.simulations);
  CHECK(distinct < whole.simulations);
  CHECK(memoised.baseline.predictionError == whole.baseline.predictionError);
  const std::size_t killedAfter = 77;
  {
    SimulationCheckpoint checkpoint(path, "analytic simulator");
    std::size_t calls = 0;
    const TestSimulator dying = [&](const ModelSettings& m, const TestCondition& c, uint32_t seed) {
      if (calls++ == killedAfter) throw Killed{};  // not a failed run: the process ends
      return analyticSimulation(m, c, seed);
    };
    CHECK_THROWS_AS(diagnose(tests, checkpoint.wrap(dying), o), Killed);
    CHECK(checkpoint.recorded() == killedAfter);
  }
  {  // The kill also cut the record being written.
    std::ofstream cut(path, std::ios::app);
    cut << "sim form=periodic;tilt=0 300 0x0p+0 0x1p-3";
  }
  SimulationCheckpoint checkpoint(path, "analytic simulator");
  CHECK(checkpoint.droppedPartialLine());
  CHECK(checkpoint.recorded() == killedAfter);
  std::size_t calls = 0;
  const Diagnosis resumed = diagnose(
      tests, checkpoint.wrap([&](const ModelSettings& m, const TestCondition& c, uint32_t seed) {
        ++calls;
        return analyticSimulation(m, c, seed);
      }),
      o);
  // Only what the killed run had not done is simulated, and the report is the same to the bit
  // (replayed curves are exact: hexadecimal floats).
  CHECK(calls == distinct - killedAfter);
  CHECK(checkpoint.replayed() == whole.simulations - calls);
  CHECK(resumed.cause == whole.cause);
  CHECK(resumed.baseline.parameters == whole.baseline.parameters);
  CHECK(resumed.baseline.predictionError == whole.baseline.predictionError);
  REQUIRE(resumed.candidates.size() == whole.candidates.size());
  for (std::size_t k = 0; k < whole.candidates.size(); ++k) {
    CHECK(resumed.candidates[k].parameters == whole.candidates[k].parameters);
    CHECK(resumed.candidates[k].predictionError == whole.candidates[k].predictionError);
  }

  // State records round-trip, and a third run replays everything.
  checkpoint.putState("porosity_curve@1e5", {0.37, 0.39, 0.41});
  SimulationCheckpoint again(path, "analytic simulator");
  CHECK(again.state().at("porosity_curve@1e5") == std::vector<double>{0.37, 0.39, 0.41});
  CHECK(again.recorded() == distinct);
  CHECK(!again.droppedPartialLine());

  // A checkpoint of other simulator options, or a corrupt record, is refused with the file, the
  // line and the fix.
  CHECK_THROWS_WITH(
      SimulationCheckpoint(path, "another simulator"),
      Catch::Contains(path) && Catch::Contains("other inputs") && Catch::Contains("delete"));
  {
    std::ofstream bad(path, std::ios::app);
    bad << "sim form=periodic 2 0x0p+0 0x1p-3 1 2 3 4 5 6 7 oops\n";
  }
  CHECK_THROWS_WITH(SimulationCheckpoint(path, "analytic simulator"),
                    Catch::Contains(path) &&
                        Catch::Contains("line " + std::to_string(2 + distinct + 2)) &&
                        Catch::Contains("oops"));
}

TEST_CASE("simulations that fail are scored, reported, and do not end the diagnosis",
          "[diagnose]") {
  const ModelSettings hidden = findModel("rolling_resistance").settings({3e4, 0.45, 0.12});
  DiagnosisOptions o = options();
  o.candidates = {"hertz", "rolling_resistance"};
  // Runs with a soft linear contact fail, as a squeezed periodic cell does in LS-DEM.
  const TestSimulator fragile = [](const ModelSettings& m, const TestCondition& c, uint32_t seed) {
    if (m.contact.normalLaw == "linear" && m.contact.normalStiffness_N_m < 6e3)
      throw std::runtime_error("periodic cell: side shorter than twice the grain reach");
    return analyticSimulation(m, c, seed);
  };
  const Diagnosis d = diagnose(measuredWith(hidden), fragile, o);
  INFO(d.summary);
  CHECK(d.failedSimulations > 0);
  CHECK(d.failedSimulations < d.simulations / 4);
  CHECK(d.summary.find("simulations failed") != std::string::npos);
  CHECK(d.summary.find("grain reach") != std::string::npos);
  CHECK(d.cause == "rolling_resistance");
  CHECK(d.candidates[1].predictionError < 0.5 * d.baseline.predictionError);

  // Failed runs are checkpointed too: a resumed diagnosis replays them as failures (with their
  // message) instead of spending the hours again, and reports the same.
  const std::string path = test::tempFolder("checkpoint-failures") + "/checkpoint.txt";
  {
    SimulationCheckpoint checkpoint(path, "fragile analytic simulator");
    const Diagnosis first = diagnose(measuredWith(hidden), checkpoint.wrap(fragile), o);
    CHECK(checkpoint.recordedFailures() > 0);
    CHECK(first.failedSimulations == d.failedSimulations);
  }
  SimulationCheckpoint checkpoint(path, "fragile analytic simulator");
  std::size_t calls = 0;
  const Diagnosis resumed = diagnose(
      measuredWith(hidden),
      checkpoint.wrap([&](const ModelSettings& m, const TestCondition& c, uint32_t seed) {
        ++calls;  // would not fail: only a replayed failure can
        return analyticSimulation(m, c, seed);
      }),
      o);
  CHECK(calls == 0);
  CHECK(resumed.failedSimulations == d.failedSimulations);
  CHECK(resumed.summary.find("grain reach") != std::string::npos);
  CHECK(resumed.baseline.predictionError == d.baseline.predictionError);
  CHECK(resumed.candidates[1].predictionError == d.candidates[1].predictionError);
}

TEST_CASE("tests at one nominal cell pressure are simulated at one pressure", "[diagnose]") {
  // The Karlsruhe 50 kPa tests read 50.4-54.3 kPa: each its own pressure would pack its own
  // porosity curve in LS-DEM (5 packings of 20-30 s each).
  std::vector<TestCondition> c(7);
  const double measured_Pa[] = {54331, 102710, 50407, 52869, 199739, 99778, 51034};
  for (std::size_t k = 0; k < c.size(); ++k) c[k].cellPressure_Pa = measured_Pa[k];
  shareCellPressures(c, 0.1);
  // Groups: {50407, 51034, 52869, 54331} -> the lower middle 51034; {99778, 102710} -> 99778;
  // {199739} alone.
  for (std::size_t k : {0, 2, 3, 6}) CHECK(c[k].cellPressure_Pa == 51034);
  for (std::size_t k : {1, 5}) CHECK(c[k].cellPressure_Pa == 99778);
  CHECK(c[4].cellPressure_Pa == 199739);
  // A group is as wide as the option, from its lowest pressure: 110 % joins, 111 % does not.
  std::vector<TestCondition> edge(3);
  edge[0].cellPressure_Pa = 1e5;
  edge[1].cellPressure_Pa = 1.1e5;
  edge[2].cellPressure_Pa = 1.11e5;
  shareCellPressures(edge, 0.1);
  CHECK(edge[1].cellPressure_Pa == 1e5);
  CHECK(edge[2].cellPressure_Pa == 1.11e5);
  std::vector<TestCondition> off = edge;
  off[1].cellPressure_Pa = 1.1e5;
  shareCellPressures(off, 0.0);
  CHECK(off[1].cellPressure_Pa == 1.1e5);

  // The diagnosis hands the simulator the shared pressures.
  std::vector<MeasuredTest> tests;
  for (double pressure : {50407.0, 54331.0, 99778.0, 102710.0}) {
    TestCondition t;
    t.id = "T" + std::to_string(tests.size() + 1);
    t.porosity0 = 0.40;
    t.cellPressure_Pa = pressure;
    t.maxAxialStrain = 0.2;
    tests.push_back(simulatedMeasurement(t.id, t.porosity0, pressure,
                                         analyticSimulation(ModelSettings(), t, 7),
                                         uint32_t(tests.size()) + 3));
  }
  std::set<double> asked;
  DiagnosisOptions o;
  o.candidates = {};
  o.evaluationsPerParameter = 2;
  o.realisations = 1;
  diagnose(
      tests,
      [&](const ModelSettings& m, const TestCondition& t, uint32_t seed) {
        asked.insert(t.cellPressure_Pa);
        return analyticSimulation(m, t, seed);
      },
      o);
  CHECK(asked == std::set<double>{50407.0, 99778.0});
}
