// The diagnosis logic on a simulator whose mechanisms leave known signatures (analytic curves,
// microseconds per run): data made with a hidden mechanism and noise must be diagnosed with that
// mechanism and a prediction error cut at least in half; data made by the baseline give `none`.
// (The same logic on LS-DEM runs is what `avatar diagnose` does; its cost keeps it out of the
// suite.)
#include "../test_helpers.h"
#include "avatar/dem/diagnose/diagnosis.h"
#include "diagnose_fixtures.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

using namespace avatar;

namespace {

// A model's curve for a test: friction sets the peak and critical stress ratios, density adds to
// the peak and the dilatancy, the contact stiffness over the pressure sets the strain to the peak
// (Hertz: a stiffness growing as p^(1/3)), rolling resistance raises the peak and the dilatancy.
// Realisations differ by 1 % in the peak.
TriaxialCurves analyticSimulation(const ModelSettings& s, const TestCondition& c, uint32_t seed) {
  if (s.form != "periodic") throw std::invalid_argument("the analytic simulator has no boundaries");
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
  return a.curves();
}

std::vector<MeasuredTest> measuredWith(const ModelSettings& hidden) {
  std::vector<MeasuredTest> tests;
  for (double porosity : {0.37, 0.40, 0.43})
    for (double pressure : {5e4, 2e5}) {
      TestCondition c;
      c.id = "T" + std::to_string(tests.size() + 1);
      c.porosity0 = porosity;
      c.cellPressure_Pa = pressure;
      c.maxAxialStrain = 0.2;
      MeasuredTest t;
      t.id = c.id;
      t.porosity0 = porosity;
      t.voidRatio0 = porosity / (1 - porosity);
      t.cellPressure_Pa = pressure;
      t.curves = analyticSimulation(hidden, c, 1000 + uint32_t(tests.size()));
      // Measurement noise on top.
      std::mt19937 rng(uint32_t(tests.size()) + 17);
      std::normal_distribution<double> noise(0.0, 1.0);
      for (std::size_t i = 0; i < t.curves.size(); ++i) {
        t.curves.stressRatio[i] += 0.01 * noise(rng);
        t.curves.volumetricStrain[i] += 5e-5 * noise(rng);
      }
      tests.push_back(t);
    }
  return tests;
}

DiagnosisOptions options() {
  DiagnosisOptions o;
  o.candidates = {"hertz", "rolling_resistance", "membrane", "platen_rotation"};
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
  // The boundary mechanisms cannot run on this simulator: reported, not chosen.
  CHECK(std::isnan(d.candidates[2].predictionError));
  CHECK(d.simulations > 0);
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

  const std::string dir = test::tempFolder("diagnosis");
  writeDiagnosisJson(dir + "/report.json", d);
  std::ifstream in(dir + "/report.json");
  std::stringstream text;
  text << in.rdbuf();
  CHECK(text.str().find("\"cause\": \"none\"") != std::string::npos);
  CHECK(text.str().find("\"friction\":") != std::string::npos);
  CHECK(text.str().find("\"significant\": false") != std::string::npos);
  CHECK_THROWS_WITH(diagnose(measuredWith(hidden), analyticSimulation,
                             [] {
                               DiagnosisOptions o;
                               o.calibrationTests = {"T9"};
                               return o;
                             }()),
                    Catch::Contains("T9"));
}
