// What one isotropic packing of a diagnosis's periodic cell costs with each kind of grains: the
// frictionless compaction (the porosity curve's first, densest packing) at 100 kPa, as
// DemSimulator packs it (issue: model discrepancy; a cell of 300 grains generated to the
// Hamburg sand's Sand Atlas statistics did not reach 100 kPa in 100,000 steps per pair):
//   avatar-bench diagnose-packing SHAPE GRAINS MAX_STEPS [SAND_ATLAS_TABLE | AVATAR_DIR]
//                [per-pair | per-node] [strain=AXIAL_STRAIN] [friction=COMPACTION_FRICTION]
//                [step=FRACTION_OF_THE_CRITICAL_STEP]
// SHAPE sphere | irregular | sand | given; the contact mode the diagnosis's (per node for sand
// and given grains) unless given; strain: load the packing on to this axial strain (default
// 1e-4: the isotropic state only); friction: the compaction friction (default 0); step: of the
// critical step (default 1; 0.723 is the Hamburg-like grains' step before the turning radius).
// Prints
//   BENCH packing shape=S contact=per_pair|per_node grains=N distinct=N
//         max_bounding_over_equivalent_radius=X steps=N reached=0|1 pressure_Pa=X porosity=X
//         wall_s=X ms_per_step=X axial_strain=X loading_steps=N final_stress_ratio=X
//         compaction_friction=X compaction_at_rest=0|1 turning_over_bounding_radius=X
//         step_over_bounding_radius_step=X step_fraction=X
#include "avatar/dem/diagnose/dem_simulator.h"
#include "avatar/dem/diagnose/grain_library.h"
#include "avatar/dem/periodic_triaxial.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

namespace avatar::bench {

void runDiagnosePacking(const std::string& shape, std::size_t grains, std::size_t maxSteps,
                        const std::vector<std::string>& extra) {
  std::string source;
  DemSimulatorOptions simulator;  // the contact mode the diagnosis resolves for this shape
  simulator.shape = shape;
  double axialStrain = 1e-4, compactionFriction = 0.0, stepFraction = 1.0;
  for (const std::string& e : extra) {
    if (e == "per-pair" || e == "per-node")
      simulator.contactMode = e == "per-node" ? ContactMode::PerNode : ContactMode::PerPair;
    else if (e.rfind("strain=", 0) == 0)
      axialStrain = std::atof(e.c_str() + 7);
    else if (e.rfind("friction=", 0) == 0)
      compactionFriction = std::atof(e.c_str() + 9);
    else if (e.rfind("step=", 0) == 0)
      stepFraction = std::atof(e.c_str() + 5);
    else
      source = e;
  }
  if (!(axialStrain > 0)) throw std::invalid_argument("strain= takes a positive axial strain");
  if (!(stepFraction > 0 && stepFraction <= 1))
    throw std::invalid_argument("step= takes a fraction of the critical step in (0, 1]");
  const std::vector<AvatarPtr> library =
      diagnosisGrains({shape, source}, defaultDistinctGrains(shape), 3.4e-4, 8.0, 2650.0);
  double elongation = 0.0;
  // The critical step's bound (Simulation::criticalTimeStep_s, linear law: one K for all) with
  // the turning radius, over what it was with the bounding radius, and the smallest ratio of
  // the two radii.
  double stepTurning = 1e300, stepBounding = 1e300, turningOverBounding = 1.0;
  for (const AvatarPtr& a : library) {
    elongation = std::max(elongation,
                          a->boundingRadius_m() / (0.5 * std::cbrt(6.0 * a->volume_m3() / M_PI)));
    const double m = a->mass_kg(), inertia = a->principalInertia_kgm2().minCoeff();
    const double rt = a->turningRadius_vox() * a->voxelSize_m(), rb = a->boundingRadius_m();
    stepTurning = std::min({stepTurning, std::sqrt(m), std::sqrt(inertia) / rt});
    stepBounding = std::min({stepBounding, std::sqrt(m), std::sqrt(inertia) / rb});
    turningOverBounding = std::min(turningOverBounding, rt / rb);
  }
  PeriodicTriaxialOptions p;  // DemSimulator::packing's: reference law (strain 1e-4 unless given)
  p.grains = grains;
  p.cellPressure_Pa = 1e5;
  p.compactionFriction = compactionFriction;
  p.axialStrain = axialStrain;
  p.contactMode = contactModeOf(simulator);
  p.axialStrainRate_1_s = 15.0;
  p.maxIsotropicSteps = maxSteps;
  p.maxServoRate_1_s = 50.0;
  p.seed = 1;
  p.timeStepFraction = stepFraction;
  const auto start = std::chrono::steady_clock::now();
  bool reached = true;
  std::size_t steps = 0, loadingSteps = 0;
  bool compactionAtRest = false;
  double pressure = 0.0, porosity = 0.0, stressRatio = 0.0;
  try {
    const PeriodicTriaxialResult r =
        runPeriodicTriaxial(library, p, &std::cerr);  // every 500 steps
    steps = r.isotropicSteps;
    pressure = p.cellPressure_Pa;
    porosity = r.porosity0;
    loadingSteps = r.loadingSteps;
    compactionAtRest = r.compactionAtRest;
    if (!r.points.empty()) stressRatio = r.points.back().stressRatio;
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
  const bool perNode = p.contactMode == ContactMode::PerNode;
  std::printf(
      "BENCH packing shape=%s contact=%s grains=%zu distinct=%zu "
      "max_bounding_over_equivalent_radius=%.3f steps=%zu reached=%d pressure_Pa=%.0f "
      "porosity=%.4f wall_s=%.1f ms_per_step=%.3f axial_strain=%g loading_steps=%zu "
      "final_stress_ratio=%.4f compaction_friction=%g compaction_at_rest=%d "
      "turning_over_bounding_radius=%.3f step_over_bounding_radius_step=%.3f step_fraction=%g\n",
      shape.c_str(), perNode ? "per_node" : "per_pair", grains, library.size(), elongation, steps,
      reached ? 1 : 0, pressure, porosity, wall,
      steps + loadingSteps > 0 ? 1e3 * wall / double(steps + loadingSteps) : 0.0, axialStrain,
      loadingSteps, stressRatio, compactionFriction, compactionAtRest ? 1 : 0, turningOverBounding,
      stepTurning / stepBounding, stepFraction);
}

}  // namespace avatar::bench
