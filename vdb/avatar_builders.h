// Ways to make an avatar: analytic shapes, closed triangle meshes, dense signed-distance grids.
// Every builder returns the avatar in its own frame (centroid at the origin, principal axes
// along x, y, z, smallest principal moment along x).
#pragma once

#include "avatar/vdb/avatar.h"
#include "avatar/vdb/triangle_mesh.h"

#include <Eigen/Core>

#include <cstdint>
#include <functional>
#include <vector>

namespace avatar {

struct AvatarOptions {
  AvatarMaterial material;
  BandWidth band;
  float nodeSpacing_vox = 0.f;  ///< maximum spacing of surface nodes; 0 = D / 10
  uint32_t seed = 1;            ///< seeds the node placement
};

AvatarPtr makeSphereAvatar(double diameter_vox, const AvatarOptions& options = {});
AvatarPtr makeEllipsoidAvatar(const Eigen::Vector3d& semiAxes_vox, const AvatarOptions& options = {});
/// Superquadric |x/a|^(2/e2) + |y/b|^(2/e2))^(e2/e1) + |z/c|^(2/e1) = 1 (Barr's exponents).
AvatarPtr makeSuperquadricAvatar(const Eigen::Vector3d& semiAxes_vox, double e1, double e2,
                                 const AvatarOptions& options = {});
/// The closed mesh of a star-shaped grain r(u) that makeStarShapedAvatar voxelises: edges near
/// half a voxel.
TriangleMesh starShapedGrainMesh(const std::function<double(const Eigen::Vector3d&)>& radius_vox);
/// A star-shaped grain r(u) (voxels) for unit directions u about the origin.
AvatarPtr makeStarShapedAvatar(const std::function<double(const Eigen::Vector3d&)>& radius_vox,
                               const AvatarOptions& options = {});
/// Where an avatar's frame sits in the input: input = centroid + axes * frame (voxel units).
struct FramePose {
  Eigen::Vector3d centroid_vox = Eigen::Vector3d::Zero();
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
};

/// A closed triangle mesh in voxel units, in any position and orientation; `pose` (optional)
/// receives where the avatar frame lies in the mesh's coordinates.
AvatarPtr makeMeshAvatar(const TriangleMesh& mesh_vox, const AvatarOptions& options = {},
                         FramePose* pose = nullptr);
/// The same with the frame given (the centroid and principal axes already known, e.g. from the
/// level set the mesh was extracted from): one mesh-to-volume pass instead of two, the cost of
/// an imaged grain's avatar. `pose` receives the frame as built: its origin is the avatar's own
/// centroid, which may differ from frame.centroid_vox by what the two estimates differ by.
AvatarPtr makeMeshAvatarInFrame(const TriangleMesh& mesh_vox, const FramePose& frame,
                                const AvatarOptions& options = {}, FramePose* pose = nullptr);
/// A dense SDF in voxel units that is already in the principal frame; its centroid becomes the
/// origin. nodesFrame_vox: nodes relative to that centroid, or empty to seed new ones.
AvatarPtr makeDenseSdfAvatar(const DenseSdf& sdf, const AvatarOptions& options = {},
                             const std::vector<Eigen::Vector3f>& nodesFrame_vox = {});

/// Closed-form volume and principal moments (per unit density) of a superquadric (Jaklic et al.
/// 2000), voxel units: used to check the builders.
double superquadricVolume(const Eigen::Vector3d& semiAxes, double e1, double e2);
Eigen::Vector3d superquadricMoments(const Eigen::Vector3d& semiAxes, double e1, double e2);

}  // namespace avatar
