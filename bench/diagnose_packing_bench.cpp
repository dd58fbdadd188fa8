// What one isotropic packing of a diagnosis's periodic cell costs with each kind of grains: the
// frictionless compaction (the porosity curve's first, densest packing) at 100 kPa, as
// DemSimulator packs it (issue: model discrepancy; a cell of 300 grains generated to the
// Hamburg sand's Sand Atlas statistics did not reach 100 kPa in 100,000 steps):
//   avatar-bench diagnose-packing SHAPE GRAINS MAX_STEPS [SAND_ATLAS_TABLE | AVATAR_DIR]
// SHAPE sphere | irregular | sand | given. Prints
//   BENCH packing shape=S grains=N distinct=N max_bounding_over_equivalent_radius=X steps=N
//         reached=0|1 pressure_Pa=X porosity=X wall_s=X ms_per_step=X
#include "avatar/dem/diagnose/grain_library.h"
#include "avatar/dem/periodic_triaxial.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <stdexcept>
#include <string>

namespace avatar::bench {

void runDiagnosePacking(const std::string& shape, std::size_t grains, std::size_t maxSteps,
                        const std::string& source) {
  const std::vector<AvatarPtr> library =
      diagnosisGrains({shape, source}, shape == "sand" ? 16 : 4, 3.4e-4, 8.0, 2650.0);
  double elongation = 0.0;
  for (const AvatarPtr& a : library)
    elongation = std::max(elongation,
                          a->boundingRadius_m() / (0.5 * std::cbrt(6.0 * a->volume_m3() / M_PI)));
  PeriodicTriaxialOptions p;  // DemSimulator::packing's: reference law, strain 1e-4
  p.grains = grains;
  p.cellPressure_Pa = 1e5;
  p.compactionFriction = 0.0;
  p.axialStrain = 1e-4;
  p.axialStrainRate_1_s = 15.0;
  p.maxIsotropicSteps = maxSteps;
  p.maxServoRate_1_s = 50.0;
  p.seed = 1;
  const auto start = std::chrono::steady_clock::now();
  bool reached = true;
  std::size_t steps = 0;
  double pressure = 0.0, porosity = 0.0;
  try {
    const PeriodicTriaxialResult r =
        runPeriodicTriaxial(library, p, &std::cerr);  // every 500 steps
    steps = r.isotropicSteps;
    pressure = p.cellPressure_Pa;
    porosity = r.porosity0;
  } catch (const std::runtime_error& e) {
    reached = false;
    steps = maxSteps;
    const std::string what = e.what();
    const std::size_t at = what.find("reached ");
    if (at != std::string::npos) pressure = std::atof(what.c_str() + at + 8);
    std::fprintf(stderr, "diagnose-packing: %s\n", e.what());
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf(
      "BENCH packing shape=%s grains=%zu distinct=%zu max_bounding_over_equivalent_radius=%.3f "
      "steps=%zu reached=%d pressure_Pa=%.0f porosity=%.4f wall_s=%.1f ms_per_step=%.3f\n",
      shape.c_str(), grains, library.size(), elongation, steps, reached ? 1 : 0, pressure, porosity,
      wall, steps > 0 ? 1e3 * wall / double(steps) : 0.0);
}

}  // namespace avatar::bench
