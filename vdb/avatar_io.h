// Avatars as standard .vdb files: one level-set FloatGrid (voxel units, world = avatar frame)
// that vdb_print and other VDB tools open, plus metadata: avatar_format_version, voxel_size_m,
// density_kg_m3, node_count, volume_vox3, principal_moments_vox5, bounding_radius_vox, and two
// binary entries (avatar_nodes, avatar_sparse_sdf) that make the round trip bit-exact.
#pragma once

#include "avatar/vdb/avatar.h"

#include <openvdb/openvdb.h>

#include <string>
#include <vector>

namespace avatar {

constexpr int kAvatarFormatVersion = 1;

/// The avatar as a FloatGrid with all of the metadata above.
openvdb::FloatGrid::Ptr avatarToGrid(const Avatar& avatar, const std::string& name = "avatar");

/// An avatar from a grid written by avatarToGrid, or from any level-set FloatGrid (values in the
/// grid's world units): then voxel size and density come from `material` and nodes are seeded.
AvatarPtr avatarFromGrid(const openvdb::FloatGrid& grid, const AvatarMaterial* material = nullptr);

/// Writes one avatar (atomically: a failed write leaves no file).
void writeAvatarVdb(const std::string& path, const Avatar& avatar);
/// Reads the first float level-set grid of a .vdb file. Errors name the file and the problem.
AvatarPtr readAvatarVdb(const std::string& path, const AvatarMaterial* material = nullptr);

}  // namespace avatar
