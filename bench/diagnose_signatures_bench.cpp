// The signatures the boundary mechanisms leave on LS-DEM runs (issue: model discrepancy): one
// test condition run by the diagnosis's own simulator as the periodic cell (baseline), the
// membrane cylinder and the cylinder with a tilting platen, at the same contact law (k_n 3e4
// N/m, mu 0.5), to 8 % axial strain, and the features a diagnosis compares:
//   avatar-bench diagnose-signatures [POROSITY] [CELL_PRESSURE_Pa] [SEEDS]
// prints per model and seed
//   BENCH signature model=ID seed=N e50_Pa=X peak_stress_ratio=X axial_strain_at_peak=X
//         max_dilatancy_rate=X critical_stress_ratio=X final_volumetric_strain=X wall_s=X
// (the cylinder is packed at the periodic cell's compaction friction: its porosity is not
// matched). About a minute per cylinder run on 2 cores (52-62 s to 8 % with its packing kept;
// the first run of a seed packs it too).
#include "avatar/dem/diagnose/curve_features.h"
#include "avatar/dem/diagnose/dem_simulator.h"
#include "avatar/dem/diagnose/mechanisms.h"

#include <chrono>
#include <cstdio>
#include <iostream>

namespace avatar::bench {

void runDiagnoseSignatures(double porosity, double cellPressure_Pa, int seeds) {
  DemSimulator simulate(DemSimulatorOptions{}, &std::cerr);
  TestCondition test;
  test.id = "signature";
  test.porosity0 = porosity;
  test.cellPressure_Pa = cellPressure_Pa;
  test.maxAxialStrain = 0.08;
  FeatureOptions f;
  f.maxAxialStrain = test.maxAxialStrain;
  for (const char* id : {"baseline", "membrane", "platen_rotation"}) {
    const ModelSettings model = findModel(id).settings({3e4, 0.5});
    for (int seed = 1; seed <= seeds; ++seed) {
      const auto start = std::chrono::steady_clock::now();
      const CurveFeatures x = curveFeatures(simulate(model, test, uint32_t(seed)), f, id);
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::printf(
          "BENCH signature model=%s seed=%d e50_Pa=%.4g peak_stress_ratio=%.4f "
          "axial_strain_at_peak=%.4f max_dilatancy_rate=%.4f critical_stress_ratio=%.4f "
          "final_volumetric_strain=%.5f wall_s=%.1f\n",
          id, seed, x.initialStiffness_Pa, x.peakStressRatio, x.axialStrainAtPeak,
          x.maxDilatancyRate, x.criticalStressRatio, x.finalVolumetricStrain, wall);
      std::fflush(stdout);
    }
  }
}

}  // namespace avatar::bench
