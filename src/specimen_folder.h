// A specimen on disk: a folder with `final_state.txt` (state_io.h: avatar id, position,
// orientation per grain) and `avatars/ID.vdb` or `avatars/ID.txt` (morphology) per shape. What
// `avatar deposit` and `avatar image` write, and `avatar scan` and triaxial configs read.
#pragma once

#include "avatar/dem/scene.h"
#include "avatar/vdb/avatar_builders.h"

#include <map>
#include <string>
#include <vector>

namespace avatar {

/// How to read morphology files (ID.txt), which hold lengths in voxels but no voxel size.
struct MorphologyUnits {
  const AvatarOptions* options = nullptr;  ///< voxel size and density; nullptr: not given
  std::string howToGive;                   ///< for the error message, e.g. "--voxel-size M"
};

/// Every ID.vdb (its own voxel size and density) and ID.txt (morphology) in a folder. Throws
/// naming the folder when it holds none, and the file and `units.howToGive` when a morphology
/// file comes without a voxel size.
std::map<std::string, AvatarPtr> readAvatarFolder(const std::string& dir,
                                                  const MorphologyUnits& units);

/// The grains of a specimen folder (or of a state file, avatars in `avatars/` beside it).
std::vector<PlacedGrain> readSpecimen(const std::string& folderOrState,
                                      const MorphologyUnits& units);

/// Writes avatars/ID.vdb for each distinct avatar (ids[g] names grain g's) and final_state.txt;
/// each file atomically.
void writeSpecimen(const std::string& dir, const std::vector<PlacedGrain>& grains,
                   const std::vector<std::string>& ids);

}  // namespace avatar
