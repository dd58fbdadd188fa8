// One parameter set of the rolling-resistance model (mu_r 0: the baseline) run on measured tests
// with a finished diagnosis's packings: what a model does on those tests, without a diagnosis
// (issue: model discrepancy; the README's table of friction and rolling resistance on the
// Karlsruhe tests):
//   avatar-bench diagnose-probe DIAGNOSIS_DIR EMIN,EMAX|- MAX_AXIAL_STRAIN KN,MU,MU_R
//                [sand-atlas=TABLE] [grains=N] [max-isotropic-steps=N] FILE...
// DIAGNOSIS_DIR/checkpoint.txt holds the runs and packings (its simulator options must be the
// defaults with that void ratio range, or none for "-", and the grains given); the probe's runs
// and packings are appended to it, as a diagnosis's are, so a probe of other parameters, or a
// diagnosis of the same options, reuses them. FILE... are the diagnosis's tests (their cell
// pressures are shared as the diagnosis shares them). Prints per test, seed 1:
//   BENCH probe test=ID simulated_porosity=X peak_stress_ratio=X critical_stress_ratio=X
//         final_volumetric_strain=X measured_peak_stress_ratio=X measured_final_volumetric_strain=X
#include "avatar/dem/diagnose/curve_features.h"
#include "avatar/dem/diagnose/dem_simulator.h"
#include "avatar/dem/diagnose/grain_library.h"
#include "avatar/dem/diagnose/mechanisms.h"
#include "avatar/dem/diagnose/simulation_checkpoint.h"

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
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
  std::vector<std::string> measured;
  for (const std::string& f : files) {  // the grains and the packing's limit, as diagnose's flags
    const std::size_t eq = f.find('=');
    const std::string key = eq == std::string::npos ? "" : f.substr(0, eq);
    double n = 0.0;
    if (key == "sand-atlas") {
      so.shape = "sand";
      so.grainSource = f.substr(eq + 1);
      so.shapes = defaultDistinctGrains(so.shape);
    } else if (key == "grains" || key == "max-isotropic-steps") {
      if (!parseExact(f.substr(eq + 1), n) || !(n >= 1)) throw std::invalid_argument(f);
      (key == "grains" ? so.grains : so.maxIsotropicSteps) = std::size_t(n);
    } else {
      measured.push_back(f);
    }
  }
  std::filesystem::create_directories(dir);
  SimulationCheckpoint checkpoint(dir + "/checkpoint.txt", describe(so));
  auto simulator = std::make_shared<DemSimulator>(so, &std::cerr);
  simulator->restoreState(checkpoint.state());
  const TestSimulator simulate = checkpoint.wrap(asTestSimulator(simulator), [&] {
    for (const auto& [key, values] : simulator->state()) checkpoint.putState(key, values);
  });
  std::vector<MeasuredTest> tests;
  std::vector<TestCondition> conditions;
  for (const std::string& f : measured) {
    tests.push_back(readMeasuredTest(f));
    conditions.push_back(conditionOf(tests.back(), maxAxialStrain));
  }
  shareCellPressures(conditions, DiagnosisOptions().pressureGroupWidth);
  FeatureOptions fo;
  fo.maxAxialStrain = maxAxialStrain;
  for (std::size_t t = 0; t < tests.size(); ++t) {
    const CurveFeatures x = curveFeatures(simulate(model, conditions[t], 1), fo, tests[t].id);
    const CurveFeatures m = curveFeatures(tests[t].curves, fo, tests[t].path);
    // matched() is a copy: find and end on one map (two temporaries' iterators printed another
    // test's porosity).
    const std::map<std::string, double> porosities = simulator->matched();
    const auto matched = porosities.find(tests[t].id);
    std::printf(
        "BENCH probe test=%s simulated_porosity=%.4f peak_stress_ratio=%.3f "
        "critical_stress_ratio=%.3f final_volumetric_strain=%.4f measured_peak_stress_ratio=%.3f "
        "measured_final_volumetric_strain=%.4f\n",
        tests[t].id.c_str(),
        matched != porosities.end() ? matched->second : conditions[t].porosity0, x.peakStressRatio,
        x.criticalStressRatio, x.finalVolumetricStrain, m.peakStressRatio, m.finalVolumetricStrain);
    std::fflush(stdout);
  }
}

}  // namespace avatar::bench
