// The zero level set as a closed triangle mesh (OpenVDB tools::volumeToMesh).
#pragma once

#include "avatar/vdb/avatar.h"
#include "avatar/vdb/triangle_mesh.h"

#include <openvdb/openvdb.h>

namespace avatar {

/// The zero level set of a level-set grid (adaptivity 0, quads split), oriented outwards, in the
/// grid's world units. The Sand Atlas meshes its grains with the same tool, so statistics of
/// these meshes compare with the atlas's.
TriangleMesh zeroLevelSetMesh(const openvdb::FloatGrid& grid);

/// An avatar's surface in its own frame, voxel units.
TriangleMesh surfaceMesh(const Avatar& avatar);

}  // namespace avatar
