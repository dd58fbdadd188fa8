// An avatar: immutable shape data of one grain in its own reference frame (centroid at the
// origin, principal axes along x, y, z), shared by every grain of that shape.
//
// Lengths inside the avatar are in voxels; the physical voxel size (metres) is carried beside
// the grid and converted only by the *_m / *_kg accessors (OpenVDB cannot hold micron voxels in
// metres, see openvdb-facts.md).
#pragma once

#include "avatar/vdb/mass_properties.h"
#include "avatar/vdb/sparse_sdf.h"

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <vector>

namespace avatar {

class Avatar;
using AvatarPtr = std::shared_ptr<const Avatar>;

/// Everything an avatar carries beside its shape.
struct AvatarMaterial {
  double voxelSize_m = 1e-5;        ///< edge of one voxel, metres
  double density_kg_m3 = 2650.0;    ///< grain density (quartz by default)
};

/// Throws std::invalid_argument naming the field when a value is zero, negative or not finite.
void validate(const AvatarMaterial& material);

class Avatar {
 public:
  /// field: the level set in index coordinates; originIndex: index coordinates of the avatar
  /// frame's origin (the centroid); nodesFrame_vox: surface nodes in the avatar frame;
  /// sphereRadius_vox: the radius of the exact sphere the field samples (centred on the origin),
  /// 0 for any other shape.
  Avatar(SparseSdf field, const Eigen::Vector3f& originIndex,
         const std::vector<Eigen::Vector3f>& nodesFrame_vox, const AvatarMaterial& material,
         float sphereRadius_vox = 0.f);

  // --- sampling (avatar frame, voxel units) ---
  /// phi and grad phi at a point of the avatar frame, in voxels.
  PhiGrad sampleFrame(float x, float y, float z) const {
    return field_.sample(x + originIndex_.x(), y + originIndex_.y(), z + originIndex_.z());
  }
  /// The same through a caller's cached accessor of this avatar's field (SparseSdf::Accessor or
  /// GrainAccessor), for many samples of one grain; frame_vox in double, as callers compute it.
  template <class CachedAccessor>
  PhiGrad sampleFrame(CachedAccessor& accessor, const Eigen::Vector3d& frame_vox) const {
    return accessor.sample(float(frame_vox.x()) + originIndex_.x(), float(frame_vox.y()) + originIndex_.y(),
                           float(frame_vox.z()) + originIndex_.z());
  }

  // --- shape ---
  const SparseSdf& field() const { return field_; }
  const Eigen::Vector3f& originIndex() const { return originIndex_; }
  std::size_t nodeCount() const { return nodeCount_; }
  /// Node n in the avatar frame, voxels (stored as 1/128-voxel fixed point).
  Eigen::Vector3f node(std::size_t n) const {
    const int16_t* run = clusterNodes(n / kClusterSize);
    const std::size_t i = n % kClusterSize;
    return Eigen::Vector3f(run[i], run[kClusterSize + i], run[2 * kClusterSize + i]) *
           kNodeStep_vox;
  }
  std::vector<Eigen::Vector3f> nodes() const;
  /// Nodes in runs of kClusterSize consecutive ones (compact: nodes are in Morton order), each
  /// with a bounding sphere (centre xyz, radius w; voxels): contact culling skips whole runs.
  static constexpr std::size_t kClusterSize = 16;
  const std::vector<Eigen::Vector4f>& nodeClusters() const { return clusters_; }
  /// Run c's nodes in kNodeStep_vox fixed point, by coordinate: kClusterSize x, then as many y,
  /// then z (what transformCluster reads four at a time). The last run is padded to the full
  /// size with copies of the last node.
  const int16_t* clusterNodes(std::size_t c) const { return nodes_.data() + 3 * kClusterSize * c; }
  /// Radius of a sphere about the origin that encloses the whole grain, voxels.
  float boundingRadius_vox() const { return boundingRadius_vox_; }
  /// The lever arm over which a force anywhere on the surface turns the grain hardest, measured
  /// against its least principal moment (voxels): r^2 / I_min is the largest of
  /// (p x n)^T I^-1 (p x n) over the surface nodes p and force directions n, widened by
  /// boundingRadius / nodeExtent for the surface beyond the nodes. A sphere's is its bounding
  /// radius; an elongated grain's is shorter: its least moment is about its long axis, which a
  /// force turns it about only over its short radius. The critical time step's rotation bound.
  float turningRadius_vox() const { return turningRadius_vox_; }
  /// Largest distance of a surface node from the origin, voxels: the surface between nodes
  /// reaches beyond it by about spacing^2 / (8 R).
  float nodeExtent_vox() const { return nodeExtent_vox_; }
  /// Where the sampled field can read inside (phi < 0), avatar frame, voxels: a radius about the
  /// origin and a box (insideExtentOf: rigorous bounds, the box within ~0.1 voxel of the sampled
  /// inside, the radius ~0.2). Contact culling skips what lies beyond.
  float insideReach_vox() const { return insideReach_vox_; }
  const Eigen::Vector3f& insideBoxLo_vox() const { return insideLo_vox_; }
  const Eigen::Vector3f& insideBoxHi_vox() const { return insideHi_vox_; }
  /// How much closer than its nearest node two such surfaces can come between nodes, voxels:
  /// s^2 / r for a node spacing s (from the node count and extent) on a grain of equivalent
  /// radius r touching its like (R* = r / 2, a surface point up to s from a node).
  float nodeGap_vox() const { return nodeGap_vox_; }
  /// Mass properties per unit density in the avatar frame (centroid ~ 0, axes ~ identity).
  const MassProperties& massProperties() const { return mass_; }
  double volume_vox3() const { return mass_.volume_vox3; }
  double equivalentDiameter_vox() const;
  /// Radius (voxels) of the exact sphere this avatar is a level set of, centred on the frame's
  /// origin; 0 when it is not one. The per-pair narrow phase uses closed forms for spheres.
  float sphereRadius_vox() const { return sphereRadius_vox_; }
  bool isSphere() const { return sphereRadius_vox_ > 0.f; }

  // --- physical quantities (SI) ---
  const AvatarMaterial& material() const { return material_; }
  double voxelSize_m() const { return material_.voxelSize_m; }
  double volume_m3() const;
  double mass_kg() const { return mass_kg(material_.density_kg_m3); }
  double mass_kg(double density_kg_m3) const;
  /// Principal moments of inertia (ascending), kg m^2.
  Eigen::Vector3d principalInertia_kgm2() const { return principalInertia_kgm2(material_.density_kg_m3); }
  Eigen::Vector3d principalInertia_kgm2(double density_kg_m3) const;
  double boundingRadius_m() const { return boundingRadius_vox_ * material_.voxelSize_m; }

  /// Bytes held by this avatar: its object, field and nodes.
  std::size_t memoryBytes() const;

  static constexpr float kNodeStep_vox = 1.f / 128.f;

 private:
  SparseSdf field_;
  Eigen::Vector3f originIndex_;
  std::vector<int16_t> nodes_;  ///< per run of kClusterSize: x..., y..., z... (clusterNodes)
  std::size_t nodeCount_ = 0;
  std::vector<Eigen::Vector4f> clusters_;
  AvatarMaterial material_;
  MassProperties mass_;
  float boundingRadius_vox_ = 0.f;
  float nodeExtent_vox_ = 0.f;
  float insideReach_vox_ = 0.f;
  Eigen::Vector3f insideLo_vox_ = Eigen::Vector3f::Zero();
  Eigen::Vector3f insideHi_vox_ = Eigen::Vector3f::Zero();
  float nodeGap_vox_ = 0.f;
  float turningRadius_vox_ = 0.f;
  float sphereRadius_vox_ = 0.f;
};

}  // namespace avatar
