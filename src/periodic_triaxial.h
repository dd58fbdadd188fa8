// The drained triaxial test as an element test in a periodic cell: no walls, no membrane, no
// wall effects, so a few dozen grains give a usable curve. The grains are packed isotropically
// at the cell pressure by packPeriodic (with a compaction friction: low packs dense, high packs
// loose), then the cell is shortened along z at a constant strain rate while the servo holds
// the lateral stress. The stresses are the contact-force
// average over the cell (there is no boundary), the volume the cell's. What a calibration loop
// runs many times (model discrepancy); the cylindrical forms are rigid_triaxial.h and
// membrane_triaxial.h.
#pragma once

#include "avatar/dem/rigid_triaxial.h"
#include "avatar/dem/state_io.h"

#include <iosfwd>
#include <vector>

namespace avatar {

struct PeriodicTriaxialOptions {
  std::size_t grains = 64;
  double cellPressure_Pa = 1e5;
  ContactParameters contact;        ///< the grain contact law under test
  double compactionFriction = 0.0;  ///< friction during isotropic compression
  double targetPorosity = 0.0;      ///< > 0: the packing's friction ramp (PeriodicPackingOptions)
  double axialStrainRate_1_s = 5.0;
  double axialStrain = 0.15;       ///< loading stops here
  double maxServoRate_1_s = 50.0;  ///< the packing servo's fastest strain rate
  double servoGain = 1.0;          ///< strain rate = gain * max rate * relative stress error
  double lateralServoGain = 20.0;  ///< the same during loading (max rate 2 x the axial one)
  double damping = 0.3;            ///< local (non-viscous) damping
  double timeStepFraction = 1.0;   ///< of the critical estimate
  /// Packing and loading: PerPair (spheres in closed form) or PerNode, which elongated grains
  /// need (PeriodicPackingOptions::contactMode); the critical time step is the mode's.
  ContactMode contactMode = ContactMode::PerPair;
  std::size_t stepsPerPoint = 25;
  std::size_t maxIsotropicSteps = 100000;
  uint32_t seed = 1;
  /// A packing made before by this function (the same library, pressure and compaction): the
  /// isotropic compression is skipped and the state re-settled with this contact law for
  /// `resettleSteps` under the isotropic servo. A calibration reuses one packing per test and
  /// seed: the packing is most of a run's steps.
  const GrainState* packing = nullptr;
  std::size_t resettleSteps = 2000;
};

struct PeriodicTriaxialResult {
  std::vector<TriaxialPoint> points;  ///< from the isotropic state (strain 0) on
  double porosity0 = 0.0;             ///< at the isotropic state
  GrainState packing;                 ///< the isotropic state loading started from
  /// Each grain's rotation angle from the start of loading to the end (rad, grain order).
  std::vector<double> grainRotation_rad;
  std::size_t isotropicSteps = 0, loadingSteps = 0;
  /// PeriodicPacking::compactionAtRest of the packing made here (a packing given: true).
  bool compactionAtRest = true;
};

/// Grain n uses library[n % size]. Throws when the isotropic state is not reached.
PeriodicTriaxialResult runPeriodicTriaxial(const std::vector<AvatarPtr>& library,
                                           const PeriodicTriaxialOptions& options,
                                           std::ostream* progress = nullptr);

}  // namespace avatar
