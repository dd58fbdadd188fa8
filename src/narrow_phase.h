// Node-to-surface contact between two sides (Kawamoto et al. 2016): the surface nodes of one grain
// are moved into the frame of the other and its level set is sampled there; a node with phi < 0
// is in contact, with overlap -phi and normal grad phi. Both grains' nodes are checked against the
// other (the contact is symmetric and no grain's node resolution decides alone). Nodes beyond
// where the other grain's field can read inside (Avatar::insideReach_vox and its inside box) are
// skipped before sampling.
//
// Two ways to turn penetrating nodes into contacts (ContactMode):
//   PerNode: every penetrating node is a contact with its own shear spring (the thesis's LS-DEM);
//   PerPair: one contact per pair at the deepest point, refined on the surface between nodes so
//            that the overlap is the true geometric one (classic pair laws such as Hertz and
//            k_n * overlap hold for the pair; this is also how Yade's LevelSet contacts work).
//            A sphere avatar against a sphere or a wall is then taken in closed form (the overlap
//            along the line of centres, or to the wall from the centre): what the search would
//            converge to, without sampling either level set.
#pragma once

#include "avatar/dem/contact_model.h"
#include "avatar/dem/contact_side.h"

#include <cstdint>
#include <vector>

namespace avatar {

enum class ContactMode { PerNode, PerPair };

/// One contact of a pair or of a grain and a wall: the history it carries between steps and what
/// this step computed.
struct ContactRecord {
  static constexpr uint32_t kSideBit = 1u << 31;  ///< key bit: the node belongs to side B
  /// Per node: node index, | kSideBit for B's nodes. Per pair: 0 or kSideBit, whose surface
  /// holds the contact point.
  uint32_t key = 0;
  ContactHistory history;
  Eigen::Vector3d point_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< pushes A away from B
  Eigen::Vector3d force_N = Eigen::Vector3d::Zero();  ///< on A
  double overlap_m = 0.0;
};

/// What one pair (or grain-wall pair) contributes this step.
struct PairResult {
  Eigen::Vector3d forceA_N = Eigen::Vector3d::Zero();    ///< B receives the opposite
  Eigen::Vector3d torqueA_Nm = Eigen::Vector3d::Zero();  ///< about A's centroid
  Eigen::Vector3d torqueB_Nm = Eigen::Vector3d::Zero();  ///< about B's centroid
  double stiffness_N_m = 0.0;  ///< sum of the normal stiffnesses engaged (time-step check)
  double normalForce_N = 0.0;  ///< sum of the contacts' normal force magnitudes
  uint32_t nodeChecks = 0;     ///< nodes that passed the bounding test and were sampled
  uint32_t deepNodes = 0;      ///< penetrating nodes deeper than the stored band
  /// When not touching: a lower bound of the distance the two must move relative to each other
  /// before they can touch (m); 0 when touching or unknown. Lets the caller skip the pair.
  double clearance_m = 0.0;
  bool checked = false;  ///< set by the caller when collide() ran this step
};

struct NarrowPhaseOptions {
  ContactMode mode = ContactMode::PerNode;
  bool refineDeepestPoint = true;  ///< per-pair mode: search the surface between nodes
  /// Per-pair mode: sphere-sphere and sphere-wall pairs in closed form (Avatar::isSphere). Off,
  /// they go through the level sets like any grain (the tests of that path turn it off).
  bool analyticSpheres = true;
};

/// Computes the contacts of A and B (B may be a wall) over one step of dt_s. `records` holds the
/// previous step's contacts (sorted by key) on entry and this step's on exit; histories carry over
/// by key. Deterministic: no shared state, fixed loop order.
void collide(const ContactSide& a, const ContactSide& b, const ContactModel& model,
             const NarrowPhaseOptions& options, double dt_s, std::vector<ContactRecord>& records,
             PairResult& result);

}  // namespace avatar
