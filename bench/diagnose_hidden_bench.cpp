// The hidden-mechanism diagnosis on LS-DEM runs (issue: model discrepancy), at sizes the test
// suite cannot afford:
//   avatar-bench diagnose-hidden MECHANISM [GRAINS] [EVALUATIONS_PER_PARAMETER] [REALISATIONS]
//                               [MAX_AXIAL_STRAIN] [MEASURED_REALISATIONS] [OUT] [curves]
// "Measured" tests are periodic-cell LS-DEM runs with MECHANISM switched on (baseline: none;
// hertz; rolling_resistance) at parameter values and seeds the diagnosis is not told, the mean
// curves of MEASURED_REALISATIONS (3) cells, as a laboratory specimen holds many cells' worth
// of grains and scatters far less than one cell, plus measurement noise: 2 pressures (50 and 400
// kPa) x 2 porosities (a quarter and three quarters into what the avatars pack at each). The
// diagnosis gets only the curves and initial states, calibrates the baseline and the hertz and
// rolling_resistance candidates on half the tests and predicts the others. A boundary
// MECHANISM (membrane, platen_rotation) is hidden in 300-grain cylinders instead, the tests at
// relative densities 0.25 and 0.75 (each form maps them onto its own porosity reach, as
// `--void-ratio-range` does), with the membrane and platen_rotation candidates; their
// "measurements" keep the runs' richer observations (the platen's tilt, the final radius
// profile, the grains' rotations), or with `curves` (the eighth argument) only the curves.
// Prints
//   BENCH diagnose tests=N candidates=N simulations=N wall_s=X cause=ID gain=X hidden=ID ...
// (simulations: the triaxial runs, the measured ones included; wall_s: this invocation's), then
// per model its errors, each test's curve error (c: calibration, p: predicted) and parameters,
// and the hidden model's own errors at the diagnosis's seeds (the floor of any calibration).
// Every run is kept in OUT/checkpoint.txt (default ./diagnose-hidden-MECHANISM): the same
// command again resumes (a whole run replayed takes a second).
#include "avatar/dem/diagnose/dem_simulator.h"
#include "avatar/dem/diagnose/discrepancy.h"
#include "avatar/dem/diagnose/simulation_checkpoint.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <string>

namespace avatar::bench {

namespace {

// The hidden model: the baseline's law at k_n = 3e4 N/m, mu = 0.5, with the mechanism on.
ModelSettings hiddenModel(const std::string& mechanism) {
  ModelSettings h;
  if (mechanism == "membrane" || mechanism == "platen_rotation") {
    h.form = "membrane";
    h.platenTilts = mechanism == "platen_rotation";
  }
  h.contact.normalLaw = "linear";
  h.contact.normalStiffness_N_m = 3e4;
  h.contact.shearStiffness_N_m = 0.7 * 3e4;
  h.contact.friction = 0.5;
  if (mechanism == "rolling_resistance") {
    h.contact.rollingFriction = 0.25;
  } else if (mechanism == "hertz") {
    h.contact.normalLaw = "hertz";
    h.contact.youngModulus_Pa = 3e9;
  } else if (mechanism != "baseline" && h.form == "periodic") {
    throw std::invalid_argument(
        "MECHANISM is baseline, hertz, rolling_resistance, membrane or platen_rotation, not " +
        mechanism);
  }
  return h;
}

}  // namespace

void runDiagnoseHidden(const std::string& mechanism, std::size_t grains,
                       std::size_t evaluationsPerParameter, std::size_t realisations,
                       double maxAxialStrain, std::size_t measuredRealisations, std::string out,
                       bool observations) {
  if (measuredRealisations < 1) throw std::invalid_argument("MEASURED_REALISATIONS is at least 1");
  const ModelSettings hidden = hiddenModel(mechanism);
  const bool boundary = hidden.form != "periodic";
  if (out.empty()) out = "diagnose-hidden-" + mechanism;
  std::filesystem::create_directories(out);
  DemSimulatorOptions so;
  so.grains = grains;
  so.axialStrainRate_1_s = 30.0;
  so.frictionSteps = {0.0, 0.5};
  so.resettleSteps = 1000;
  // Boundary mechanisms: tests by relative density (a void ratio range of the Karlsruhe sand's
  // width), which the cylinder and the cell each map onto what they pack.
  const double eMin = 0.677, eMax = 1.054;
  if (boundary) {
    so.minVoidRatio = eMin;
    so.maxVoidRatio = eMax;
  }
  const auto simulator = std::make_shared<DemSimulator>(so, &std::cerr);
  SimulationCheckpoint checkpoint(out + "/checkpoint.txt", describe(so));
  simulator->restoreState(checkpoint.state());
  const TestSimulator simulate = checkpoint.wrap(asTestSimulator(simulator), [&] {
    for (const auto& [key, values] : simulator->state()) checkpoint.putState(key, values);
  });
  const auto start = std::chrono::steady_clock::now();

  std::vector<MeasuredTest> tests;
  for (double pressure : {5e4, 4e5}) {
    const std::vector<double>& curve = simulator->porosityCurve(pressure);
    for (double along : {0.25, 0.75}) {
      TestCondition c;
      c.id = "T" + std::to_string(tests.size() + 1);
      // Relative density 1 - along: the porosity of that void ratio.
      const double e = eMin + along * (eMax - eMin);
      c.porosity0 = boundary ? e / (1 + e) : curve.front() + along * (curve.back() - curve.front());
      c.cellPressure_Pa = pressure;
      c.maxAxialStrain = maxAxialStrain;
      // Seeds 900 + 10 m + k: realisations the diagnosis (seeds 1, 2, ...) never runs.
      std::vector<TriaxialCurves> cells;
      for (std::size_t m = 0; m < measuredRealisations; ++m)
        cells.push_back(simulate(hidden, c, 900 + uint32_t(10 * m + tests.size())));
      TriaxialCurves measured = meanCurves(cells);
      if (!observations) {
        measured.platenTilt_rad.clear();
        measured.finalRadius = {};
        measured.grainRotation_rad.clear();
      }
      tests.push_back(simulatedMeasurement(c.id, c.porosity0, pressure, std::move(measured),
                                           17 + uint32_t(tests.size())));
    }
  }
  DiagnosisOptions o;
  o.candidates = boundary ? std::vector<std::string>{"membrane", "platen_rotation"}
                          : std::vector<std::string>{"hertz", "rolling_resistance"};
  o.realisations = realisations;
  o.evaluationsPerParameter = evaluationsPerParameter;
  o.progress = &std::cerr;
  const Diagnosis d = diagnose(tests, simulate, o);
  writeDiagnosisJson(out + "/report.json", d);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cerr << d.summary;
  const ModelFit* named = nullptr;
  for (const ModelFit& f : d.candidates)
    if (f.id == d.cause) named = &f;
  double best = 0.0;
  for (const ModelFit& f : d.candidates) best = std::max(best, f.gain);
  std::printf(
      "BENCH diagnose tests=%zu candidates=%zu simulations=%zu wall_s=%.1f cause=%s gain=%.3f "
      "hidden=%s observations=%s grains=%zu evaluations_per_parameter=%zu realisations=%zu "
      "measured_realisations=%zu baseline_prediction_error=%.4f best_gain=%.3f replayed=%zu\n",
      tests.size(), o.candidates.size(), d.simulations + tests.size() * measuredRealisations, wall,
      d.cause.c_str(), named ? named->gain : 0.0, mechanism.c_str(),
      observations ? "all" : "curves", grains, evaluationsPerParameter, realisations,
      measuredRealisations, d.baseline.predictionError, best, checkpoint.replayed());
  // Per model, its calibration and prediction errors and each test's curve error (of the
  // realisations' mean curves; c: calibration test, p: predicted).
  auto line = [&](const ModelFit& f) {
    std::printf(
        "  %s calibration_error=%.4f prediction_error=%.4f standard_error=%.4f gain=%.3f "
        "drop_standard_error=%.4f significant=%d",
        f.id.c_str(), f.calibrationError, f.predictionError, f.predictionStandardError, f.gain,
        f.dropStandardError, int(f.significant));
    for (std::size_t t = 0; t < tests.size() && t < f.testErrors.size(); ++t) {
      const bool calibrated = std::find(d.calibrationTests.begin(), d.calibrationTests.end(),
                                        tests[t].id) != d.calibrationTests.end();
      std::printf(" %s%s=%.3f", tests[t].id.c_str(), calibrated ? "c" : "p", f.testErrors[t]);
    }
    for (std::size_t k = 0; k < f.parameters.size(); ++k)
      std::printf(" %s=%.4g", f.parameterNames[k].c_str(), f.parameters[k]);
    std::printf("\n");
  };
  line(d.baseline);
  for (const ModelFit& f : d.candidates) line(f);
  // The hidden model itself at the diagnosis's seeds: the floor no calibration can beat with
  // these realisations. Near the calibrated candidate's error, the scatter limits the diagnosis;
  // far below it, the optimiser's budget does.
  std::vector<double> hiddenErrors;
  double calibration = 0.0, prediction = 0.0;
  std::size_t calibrated = 0;
  for (const MeasuredTest& t : tests) {
    const TestCondition c = conditionOf(t, o.maxAxialStrain);  // as the diagnosis runs it
    std::vector<TriaxialCurves> runs;
    for (std::size_t r = 0; r < realisations; ++r)
      runs.push_back(simulate(hidden, c, o.seed + uint32_t(r)));
    hiddenErrors.push_back(curveError(t.curves, meanCurves(runs), o.maxAxialStrain).combined);
    const bool isCalibration = std::find(d.calibrationTests.begin(), d.calibrationTests.end(),
                                         t.id) != d.calibrationTests.end();
    (isCalibration ? calibration : prediction) += hiddenErrors.back();
    calibrated += isCalibration ? 1 : 0;
  }
  std::printf("  hidden_model calibration_error=%.4f prediction_error=%.4f",
              calibration / double(std::max<std::size_t>(calibrated, 1)),
              prediction / double(std::max<std::size_t>(tests.size() - calibrated, 1)));
  for (std::size_t t = 0; t < tests.size(); ++t)
    std::printf(" %s=%.3f", tests[t].id.c_str(), hiddenErrors[t]);
  std::printf("\n");
}

}  // namespace avatar::bench
