// One parameter set of the rolling-resistance model (mu_r 0: the baseline) run on measured tests
// with a finished diagnosis's packings: what a model does on those tests, without a diagnosis
// (issue: model discrepancy; the README's table of friction and rolling resistance on the
// Karlsruhe tests):
//   avatar-bench diagnose-probe DIAGNOSIS_DIR EMIN,EMAX|- MAX_AXIAL_STRAIN KN,MU,MU_R FILE...
// DIAGNOSIS_DIR/checkpoint.txt is read, never written (its simulator options must be the
// defaults with that void ratio range, or none for "-"); FILE... are the diagnosis's tests (their
// cell pressures are shared as the diagnosis shares them). Prints per test, seed 1:
//   BENCH probe test=ID simulated_porosity=X peak_stress_ratio=X critical_stress_ratio=X
//         final_volumetric_strain=X measured_peak_stress_ratio=X measured_final_volumetric_strain=X
#include "avatar/dem/diagnose/curve_features.h"
#include "avatar/dem/diagnose/dem_simulator.h"
#include "avatar/dem/diagnose/mechanisms.h"
#include "avatar/dem/diagnose/simulation_checkpoint.h"

#include <cstdio>
#include <iostream>
#include <sstream>
#include <stdexcept>

namespace avatar::bench {
namespace {

std::vector<double> numbers(const std::string& text, std::size_t count, const char* what) {
  std::vector<double> out;
  std::istringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    double x = 0.0;
    if (!parseExact(item, x)) throw std::invalid_argument(std::string(what) + ": " + text);
    out.push_back(x);
  }
  if (out.size() != count) throw std::invalid_argument(std::string(what) + ": " + text);
  return out;
}

}  // namespace

void runDiagnoseProbe(const std::string& dir, const std::string& voidRatios, double maxAxialStrain,
                      const std::string& parameters, const std::vector<std::string>& files) {
  DemSimulatorOptions so;
  if (voidRatios != "-") {
    const std::vector<double> e = numbers(voidRatios, 2, "EMIN,EMAX");
    so.minVoidRatio = e[0];
    so.maxVoidRatio = e[1];
  }
  const ModelSettings model =
      findModel("rolling_resistance").settings(numbers(parameters, 3, "KN,MU,MU_R"));
  const SimulationCheckpoint checkpoint(dir + "/checkpoint.txt", describe(so));
  DemSimulator simulate(so, &std::cerr);
  simulate.restoreState(checkpoint.state());
  std::vector<MeasuredTest> tests;
  std::vector<TestCondition> conditions;
  for (const std::string& f : files) {
    tests.push_back(readMeasuredTest(f));
    conditions.push_back(conditionOf(tests.back(), maxAxialStrain));
  }
  shareCellPressures(conditions, DiagnosisOptions().pressureGroupWidth);
  FeatureOptions fo;
  fo.maxAxialStrain = maxAxialStrain;
  for (std::size_t t = 0; t < tests.size(); ++t) {
    const CurveFeatures x = curveFeatures(simulate(model, conditions[t], 1), fo, tests[t].id);
    const CurveFeatures m = curveFeatures(tests[t].curves, fo, tests[t].path);
    const auto matched = simulate.matched().find(tests[t].id);
    std::printf(
        "BENCH probe test=%s simulated_porosity=%.4f peak_stress_ratio=%.3f "
        "critical_stress_ratio=%.3f final_volumetric_strain=%.4f measured_peak_stress_ratio=%.3f "
        "measured_final_volumetric_strain=%.4f\n",
        tests[t].id.c_str(),
        matched != simulate.matched().end() ? matched->second : conditions[t].porosity0,
        x.peakStressRatio, x.criticalStressRatio, x.finalVolumetricStrain, m.peakStressRatio,
        m.finalVolumetricStrain);
    std::fflush(stdout);
  }
}

}  // namespace avatar::bench
