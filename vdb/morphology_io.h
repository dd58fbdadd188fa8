// The text "morphology" format of the earlier LS-DEM codes (Kawamoto et al.), lengths in voxels:
//   line 1: mass (voxel^3 at unit density)
//   line 2: the three principal moments of inertia (voxel^5 at unit density)
//   line 3: the centroid in grid coordinates
//   line 4: the number of surface nodes N
//   line 5: 3N node coordinates, relative to the centroid in the principal frame
//   line 6: the bounding radius
//   line 7: grid dimensions nx ny nz
//   line 8: nx*ny*nz level-set values, x fastest
// The grid is taken to be in the principal frame already (as those codes write it).
#pragma once

#include "avatar/vdb/avatar_builders.h"

#include <string>

namespace avatar {

/// Reads a morphology file; mass properties are recomputed from the level set, nodes kept.
AvatarPtr readMorphology(const std::string& path, const AvatarOptions& options = {});
/// Writes a morphology file (atomically).
void writeMorphology(const std::string& path, const Avatar& avatar);

}  // namespace avatar
