// Between triangle meshes and level sets: the zero level set as a closed mesh
// (tools::volumeToMesh) and a mesh as a level-set grid (tools::meshToSignedDistanceField).
#pragma once

#include "avatar/vdb/avatar.h"
#include "avatar/vdb/triangle_mesh.h"

#include <openvdb/openvdb.h>

namespace avatar {

/// The zero level set of a level-set grid (adaptivity 0, quads split), oriented outwards, in the
/// grid's world units. The Sand Atlas meshes its grains with the same tool, so statistics of
/// these meshes compare with the atlas's.
TriangleMesh zeroLevelSetMesh(const openvdb::FloatGrid& grid);

/// A closed mesh (voxel units) as a level-set grid with unit voxels, exact distances within the
/// given band widths (voxels). The mesh is moved by kMeshOffset_vox first: OpenVDB mis-signs voxel
/// centres lying exactly on a face (a box with faces on integer coordinates came out 4 % too
/// large), and meshes from CAD or from a principal-frame transform often put faces there.
openvdb::FloatGrid::Ptr levelSetFromMesh(const TriangleMesh& mesh_vox, float exterior_vox, float interior_vox);
inline const Eigen::Vector3d kMeshOffset_vox(1.234567e-3, 2.345678e-3, 3.456789e-3);

/// An avatar's surface in its own frame, voxel units.
TriangleMesh surfaceMesh(const Avatar& avatar);

}  // namespace avatar
