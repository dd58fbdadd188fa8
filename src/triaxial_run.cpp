#include "avatar/dem/triaxial_run.h"

#include "avatar/dem/box_deposition.h"
#include "avatar/dem/specimen_folder.h"
#include "avatar/dem/state_io.h"
#include "avatar/dem/step_benchmark.h"
#include "avatar/vdb/avatar_builders.h"
#include "avatar/vdb/avatar_io.h"
#include "avatar/vdb/morphology_io.h"

#include <filesystem>
#include <map>
#include <ostream>
#include <stdexcept>

namespace avatar {
std::vector<Body> givenSpecimenGrains(const TriaxialConfig& config) {
  AvatarOptions morphology;
  morphology.material.density_kg_m3 = config.density_kg_m3;
  morphology.material.voxelSize_m = config.avatarsVoxel_m;
  const MorphologyUnits units{config.avatarsVoxel_m > 0 ? &morphology : nullptr,
                              "avatars_voxel_m (m) in the config"};
  return bodiesFromState(readGrainState(config.stateFile),
                         readAvatarFolder(config.avatarsDir, units));
}

std::vector<AvatarPtr> specimenLibrary(const TriaxialConfig& config) {
  AvatarOptions ao;
  ao.material.voxelSize_m = config.d50_m / config.voxelsPerDiameter;
  ao.material.density_kg_m3 = config.density_kg_m3;
  std::vector<AvatarPtr> library;
  for (std::size_t k = 1; k <= config.shapes; ++k)
    library.push_back(config.shape == "sphere"
                          ? makeSphereAvatar(config.voxelsPerDiameter, ao)
                          : makeIrregularGrain(config.voxelsPerDiameter, uint32_t(k), ao));
  return library;
}

TriaxialRun::TriaxialRun(const TriaxialConfig& config, bool resuming, std::ostream* progress)
    : config_(config), compactionFriction_(config.triaxial.compactionFriction) {
  if (!config.stateFile.empty()) {
    specimen_ = std::make_unique<RigidTriaxial>(givenSpecimenGrains(config), config.triaxial);
    return;
  }
  const std::vector<AvatarPtr> library = specimenLibrary(config);
  if (config.targetPorosity > 0 && !resuming)  // a resume overwrites the grains' state
    specimen_ = compactToPorosity(library, config.triaxial, config.targetPorosity, 0.005, 6,
                                  compactionFriction_, progress);
  else
    specimen_ = std::make_unique<RigidTriaxial>(library, config.triaxial);
}

TriaxialRun::TriaxialRun(const TriaxialConfig& config, std::vector<Body> grains)
    : config_(config),
      specimen_(std::make_unique<RigidTriaxial>(std::move(grains), config.triaxial)),
      compactionFriction_(config.triaxial.compactionFriction) {}

void TriaxialRun::compactIsotropically(std::ostream* progress) {
  bool reached = false;
  isotropicSteps_ = specimen_->compactIsotropically(kIsotropicTolerance, kIsotropicCalmSteps,
                                                    kMaxIsotropicSteps, reached, progress);
  if (!reached)
    throw std::runtime_error("isotropic compression did not reach the cell pressure in " +
                             std::to_string(kMaxIsotropicSteps) +
                             " steps; raise max_wall_speed_m_s or servo_gain");
  specimen_->startLoading();
  if (config_.form != "membrane") return;
  // The rigid form prepared the specimen; now the membrane and the tilting platen take over.
  membrane_ = std::make_unique<MembraneTriaxial>(*specimen_, config_.triaxial, config_.membrane);
  if (progress)
    *progress << "rigid isotropic state after " << isotropicSteps_ << " steps: radius "
              << specimen_->state().radius_m << " m, porosity " << specimen_->porosity()
              << "; membrane fitted: " << membrane_->membrane().spheres() << " spheres\n";
  isotropicSteps_ += membrane_->compactIsotropically(kIsotropicTolerance, kIsotropicCalmSteps,
                                                     kMaxIsotropicSteps, reached, progress);
  if (!reached)
    throw std::runtime_error("isotropic compression in the membrane did not settle in " +
                             std::to_string(kMaxIsotropicSteps) + " steps; raise servo_gain");
  membrane_->startLoading();
}

void TriaxialRun::resume(const TriaxialProgress& progress, const std::string& checkpointBin) {
  if (progress.form != config_.form)
    throw std::runtime_error("the run was form = " + progress.form + ", the config says " +
                             config_.form);
  if (progress.membrane)
    membrane_ = std::make_unique<MembraneTriaxial>(*specimen_, config_.triaxial, config_.membrane,
                                                   &*progress.membrane);
  else
    specimen_->resumeLoading(progress.h0_m, progress.v0_m3);
  (membrane_ ? membrane_->simulation() : specimen_->simulation()).loadCheckpoint(checkpointBin);
  isotropicSteps_ = progress.isotropicSteps;
  compactionFriction_ = progress.compactionFriction;
}

TriaxialProgress TriaxialRun::progress() const {
  TriaxialProgress p;
  p.form = config_.form;
  p.isotropicSteps = isotropicSteps_;
  p.compactionFriction = compactionFriction_;
  p.h0_m = specimen_->startHeight_m();
  p.v0_m3 = specimen_->startVolume_m3();
  if (membrane_) p.membrane = membrane_->resumeState();
  return p;
}

void TriaxialRun::stepAxial() { membrane_ ? membrane_->stepAxial() : specimen_->stepAxial(); }

const Simulation& TriaxialRun::simulation() const {
  return membrane_ ? membrane_->simulation() : specimen_->simulation();
}

TriaxialPoint TriaxialRun::point() const {
  TriaxialPoint p = membrane_ ? membrane_->point() : specimen_->point();
  // The contact-force stress beside the boundary stresses (they agree at equilibrium):
  // sigma = sum F (x) branch / V over every contact, walls and membrane included (the
  // Christoffersen form of analysis/contact_stress.h, here without the analysis layer).
  const double volume = membrane_ ? membrane_->state().volume_m3 : specimen_->state().volume_m3;
  Eigen::Matrix3d s = Eigen::Matrix3d::Zero();
  for (const ContactOutput& c : simulation().contacts()) s += c.force_N * c.branch_m.transpose();
  s /= volume;
  p.contactAxial_Pa = s(2, 2);
  p.contactRadial_Pa = 0.5 * (s(0, 0) + s(1, 1));
  return p;
}

std::vector<TriaxialPoint> runTriaxialCurves(const TriaxialConfig& config,
                                             std::size_t stepsPerPoint, std::ostream* progress) {
  TriaxialRun run(config, false, progress);
  return runTriaxialCurves(run, config.axialStrain, stepsPerPoint, progress);
}

std::vector<TriaxialPoint> runTriaxialCurves(TriaxialRun& run, double axialStrain,
                                             std::size_t stepsPerPoint, std::ostream* progress,
                                             std::vector<double>* grainRotation_rad) {
  run.compactIsotropically(progress);
  std::vector<TriaxialPoint> rows{run.point()};
  const std::vector<Eigen::Quaterniond> start = grainOrientations(run.simulation().bodies());
  for (std::size_t step = 1; rows.back().axialStrain < axialStrain; ++step) {
    run.stepAxial();
    if (step % stepsPerPoint == 0) rows.push_back(run.point());
  }
  if (grainRotation_rad)
    *grainRotation_rad = grainRotationAngles_rad(start, run.simulation().bodies());
  return rows;
}

}  // namespace avatar
