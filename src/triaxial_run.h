// One triaxial test of either form as a library object, for the `avatar triaxial` verb and for
// loops that run many tests (calibration): the specimen built from a config (generated and
// compacted, or given), isotropic compression to the cell pressure (form = membrane: then the
// membrane and the tilting platen fitted and the isotropic state regained in them), drained axial
// loading, and the curve point of each moment with the contact-force stress beside the
// boundary stresses. Files are the caller's business.
#pragma once

#include "avatar/dem/membrane_triaxial.h"
#include "avatar/dem/rigid_triaxial.h"
#include "avatar/dem/triaxial_checkpoint.h"
#include "avatar/dem/triaxial_config.h"

#include <iosfwd>
#include <memory>
#include <vector>

namespace avatar {

/// The grains of a given specimen (config.stateFile placements with config.avatarsDir's
/// ID.vdb / ID.txt avatars); throws naming the folder or file.
std::vector<Body> givenSpecimenGrains(const TriaxialConfig& config);
/// The config's avatar library: `shapes` sand-like grains (or spheres) of D50.
std::vector<AvatarPtr> specimenLibrary(const TriaxialConfig& config);

/// How a run compacts isotropically (both forms): the stresses' relative tolerance, the calm
/// window (StressWindow, steps) and the most steps before it gives up.
constexpr double kIsotropicTolerance = 0.01;
constexpr std::size_t kIsotropicCalmSteps = 500;
constexpr std::size_t kMaxIsotropicSteps = 400000;

class TriaxialRun {
 public:
  /// Builds the rigid-form specimen: given, or generated and (target_porosity > 0 and not
  /// `resuming`) compacted to the target by bisection on the compaction friction.
  TriaxialRun(const TriaxialConfig& config, bool resuming, std::ostream* progress = nullptr);
  /// The rigid-form specimen of `grains` as placed (a packing kept from an earlier run; the
  /// config's grain count, shape and target porosity are not used): walls just clear of them.
  TriaxialRun(const TriaxialConfig& config, std::vector<Body> grains);
  TriaxialRun(const TriaxialRun&) = delete;
  TriaxialRun& operator=(const TriaxialRun&) = delete;

  /// Isotropic compression in the rigid form, then for form = membrane the membrane fitted and
  /// compressed again; loading starts from there. Throws when the pressure is not reached.
  void compactIsotropically(std::ostream* progress = nullptr);
  /// Puts a checkpoint's state on the specimen built from the same config.
  void resume(const TriaxialProgress& progress, const std::string& checkpointBin);
  /// What a checkpoint needs besides the simulation (phase counters are the caller's).
  TriaxialProgress progress() const;

  void stepAxial();
  /// The curve point now, with the contact-force stress (all contacts over the enclosed volume).
  TriaxialPoint point() const;

  const Simulation& simulation() const;
  const MembraneTriaxial* membrane() const { return membrane_.get(); }
  const RigidTriaxial& rigid() const { return *specimen_; }
  std::size_t isotropicSteps() const { return isotropicSteps_; }
  double compactionFriction() const { return compactionFriction_; }

 private:
  TriaxialConfig config_;
  std::unique_ptr<RigidTriaxial> specimen_;
  std::unique_ptr<MembraneTriaxial> membrane_;
  std::size_t isotropicSteps_ = 0;
  double compactionFriction_ = 0.0;
};

/// A whole test without files: isotropic compression, then loading to config.axialStrain with
/// a curve point every `stepsPerPoint` steps (the first at the isotropic state).
std::vector<TriaxialPoint> runTriaxialCurves(const TriaxialConfig& config,
                                             std::size_t stepsPerPoint = 50,
                                             std::ostream* progress = nullptr);
/// The same for a run already built (from given grains, say), loaded to `axialStrain`;
/// `grainRotation_rad`, when given, receives each grain's rotation angle over the loading.
std::vector<TriaxialPoint> runTriaxialCurves(TriaxialRun& run, double axialStrain,
                                             std::size_t stepsPerPoint = 50,
                                             std::ostream* progress = nullptr,
                                             std::vector<double>* grainRotation_rad = nullptr);

}  // namespace avatar
