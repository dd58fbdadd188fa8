// The LS-DEM engine: bodies, walls and an optional periodic cell advanced by explicit steps.
// One step: (re)build candidate pairs when needed, node-to-surface contacts of every pair and
// every grain-wall pair in parallel (TBB), forces summed in a fixed order (so 1 and N threads give
// bit-identical trajectories), then every body integrated in parallel.
#pragma once

#include "avatar/dem/body.h"
#include "avatar/dem/broad_phase.h"
#include "avatar/dem/contact_model.h"
#include "avatar/dem/narrow_phase.h"
#include "avatar/dem/periodic_cell.h"
#include "avatar/dem/rigid_body_motion.h"
#include "avatar/dem/wall.h"

#include <Eigen/Core>

#include <cstdint>
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

namespace avatar {

struct SimulationOptions {
  double timeStep_s = 1e-6;
  Eigen::Vector3d gravity_m_s2 = Eigen::Vector3d::Zero();
  ContactParameters contact;                       ///< grain-grain contacts (walls carry their own)
  std::vector<ContactParameters> boundaryContact;  ///< grain - body of group k: entry k - 1
  NarrowPhaseOptions narrowPhase;
  Damping damping;
  double skin_m = 0.0;  ///< broad-phase skin; 0 = 0.2 x the largest bounding radius
  /// Run even when the time step exceeds the critical estimate (the run may blow up).
  bool allowUnstableTimeStep = false;
};

/// One contact as the analysis sees it (SI, world frame).
struct ContactOutput {
  int64_t a = 0;  ///< body index
  int64_t b = 0;  ///< body index (a boundary body for a grain-membrane contact), -1 - wall index
  Eigen::Vector3d point_m, normal, force_N;  ///< normal and force act on a
  /// From b's centroid (its periodic image) to a's; for a wall, from the contact point to a's
  /// centroid (so that sum F (x) branch over all contacts / V is the stress in the walled volume).
  Eigen::Vector3d branch_m;
  double overlap_m = 0.0;
};

struct StepStatistics {
  std::size_t pairs = 0;          ///< candidate pairs in the Verlet list
  std::size_t touchingPairs = 0;  ///< grain-grain pairs with at least one contact
  std::size_t checkedPairs = 0;   ///< pairs whose contacts were computed (the others were clear)
  std::size_t contacts = 0;       ///< contacts (nodes or pairs) including walls
  uint64_t nodeChecks = 0;        ///< level-set samples of nodes this step
  uint64_t deepNodes = 0;         ///< nodes deeper than the stored band (overlap too large)
  double largestStiffnessRatio = 0.0;  ///< max over bodies of dt / (2 sqrt(m / k_engaged))
};

class Simulation {
 public:
  Simulation(std::vector<Body> bodies, const SimulationOptions& options);

  std::size_t addWall(const Wall& wall);
  void setPeriodicCell(const PeriodicCell& cell);
  /// Forces added to the bodies' contact forces every step before integration (N, world, at the
  /// centroids), e.g. a membrane's bonds and pressure. Must depend only on the state, so that a
  /// run stays deterministic.
  using ExternalForces = std::function<void(const Simulation&, std::vector<Eigen::Vector3d>&)>;
  void setExternalForces(ExternalForces f) { external_ = std::move(f); }

  /// Critical time step estimate (s): 2 sqrt(m / K) and its rotational analogue
  /// 2 sqrt(I_min / (K r^2)), r the avatar's turning radius, over all bodies; K the stiffness of
  /// the springs a grain carries in a dense packing (12 contacts per grain, 2 nodes per contact in
  /// per-node mode) at an overlap of 1 % of its diameter.
  double criticalTimeStep_s() const;

  /// One step. Throws std::runtime_error when the time step exceeds the critical estimate (unless
  /// allowed) or the state turns non-finite.
  void step();

  struct RunOptions {
    std::size_t steps = 0;
    std::string checkpointPath;  ///< written atomically every checkpointEvery steps
    std::size_t checkpointEvery = 0;
    std::ostream* progress = nullptr;  ///< steps, time, steps/s, time left; every progressEvery_s
    double progressEvery_s = 5.0;
    std::function<void(const Simulation&)> everyStep;  ///< called after each step
  };
  void run(const RunOptions& options);
  /// `steps` steps, quietly.
  void run(std::size_t steps) {
    for (std::size_t n = 0; n < steps; ++n) step();
  }

  // --- state ---
  const std::vector<Body>& bodies() const { return bodies_; }
  std::vector<Body>& bodies() { return bodies_; }
  const std::vector<Wall>& walls() const { return walls_; }
  std::vector<Wall>& walls() { return walls_; }
  const PeriodicCell& periodicCell() const { return cell_; }
  PeriodicCell& periodicCell() { return cell_; }
  const SimulationOptions& options() const { return options_; }
  void setTimeStep(double dt_s) { options_.timeStep_s = dt_s; }
  /// New grain-grain contact parameters from the next step on (contact histories are kept);
  /// e.g. friction off while a specimen is compacted, on for loading. The time step is checked
  /// again at the next step.
  void setContactParameters(const ContactParameters& contact);
  double time_s() const { return time_s_; }
  uint64_t stepCount() const { return step_; }

  // --- results of the last step ---
  /// Force the grains exert on wall w (N).
  const Eigen::Vector3d& wallForce_N(std::size_t w) const { return wallForce_[w]; }
  /// Sum of the normal force magnitudes on wall w (N): for a cylinder, whose force vector sums
  /// to about zero, this over its area is the radial stress.
  double wallNormalForce_N(std::size_t w) const { return wallNormalForce_[w]; }
  /// Moment of the grains' forces on wall w about its point_m (N m).
  const Eigen::Vector3d& wallMoment_Nm(std::size_t w) const { return wallMoment_[w]; }
  const Eigen::Vector3d& force_N(std::size_t body) const { return force_[body]; }
  const Eigen::Vector3d& torque_Nm(std::size_t body) const { return torque_[body]; }
  const StepStatistics& statistics() const { return stats_; }
  /// Average stress from grain-grain contacts (boundary bodies and walls left out),
  /// sigma = (1/V) sum F (x) branch, compression > 0;
  /// V = the periodic cell's volume (or `volume_m3` when given).
  Eigen::Matrix3d contactStress_Pa(double volume_m3 = 0.0) const;
  std::vector<ContactOutput> contacts() const;
  double kineticEnergy_J() const;

  // --- restart ---
  /// Everything a resumed run needs (bodies' dynamic state, walls, cell, contact histories, pair
  /// list), binary, written to a temporary file and renamed.
  void saveCheckpoint(const std::string& path) const;
  /// Restores a checkpoint onto a simulation built from the same bodies (same avatars in the same
  /// order); throws naming the file and what does not match.
  void loadCheckpoint(const std::string& path);

 private:
  /// A candidate pair's contacts and, while apart, its clearance (m): the relative motion it can
  /// take before it may touch, used up step by step before the pair is checked again.
  struct PairState {
    CandidatePair key;
    std::vector<ContactRecord> records;
    PairResult result;
    double clearance_m = 0.0;
  };
  struct WallContact {
    uint32_t body = 0;
    std::vector<ContactRecord> records;
    PairResult result;
    double clearance_m = 0.0;
  };
  /// Upper bound of how far any surface point of a moves relative to b over the last step.
  double relativeMotion_m(const Body& a, const Body& b, const Eigen::Vector3d& shift_m) const;
  void rebuildPairs();
  void updateWallCandidates();
  Eigen::Vector3d imageShift_m(const CandidatePair& p) const;
  void checkTimeStep() const;

  std::vector<Body> bodies_;
  SimulationOptions options_;
  ContactModel model_;
  std::vector<Wall> walls_;
  std::vector<ContactModel> wallModels_;
  PeriodicCell cell_;
  BroadPhase broadPhase_;
  std::vector<PairState> pairs_;
  std::vector<std::vector<WallContact>> wallContacts_;  ///< per wall, sorted by body
  std::vector<ContactModel> boundaryModels_;
  ExternalForces external_;
  std::vector<Eigen::Vector3d> force_, torque_, wallForce_, wallMoment_;
  std::vector<double> wallNormalForce_;
  StepStatistics stats_;
  double time_s_ = 0.0;
  uint64_t step_ = 0;
  bool timeStepChecked_ = false;
};

}  // namespace avatar
