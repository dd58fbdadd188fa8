#include "avatar/dem/specimen_folder.h"

#include "avatar/dem/state_io.h"
#include "avatar/vdb/avatar_io.h"
#include "avatar/vdb/morphology_io.h"

#include <filesystem>
#include <set>
#include <stdexcept>

namespace avatar {

namespace fs = std::filesystem;

std::map<std::string, AvatarPtr> readAvatarFolder(const std::string& dir,
                                                  const MorphologyUnits& units) {
  if (!fs::is_directory(dir)) throw std::runtime_error(dir + ": no such avatar folder");
  std::map<std::string, AvatarPtr> avatars;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string id = entry.path().stem().string(), ext = entry.path().extension().string();
    if (ext == ".vdb") {
      avatars[id] = readAvatarVdb(entry.path().string());
    } else if (ext == ".txt") {
      if (!units.options)
        throw std::runtime_error(entry.path().string() + ": a morphology file needs " +
                                 units.howToGive);
      avatars[id] = readMorphology(entry.path().string(), *units.options);
    }
  }
  if (avatars.empty())
    throw std::runtime_error(dir + ": no avatars (ID.vdb or ID.txt) in the folder");
  return avatars;
}

std::vector<PlacedGrain> readSpecimen(const std::string& folderOrState,
                                      const MorphologyUnits& units) {
  const fs::path statePath = fs::is_directory(folderOrState)
                                 ? fs::path(folderOrState) / "final_state.txt"
                                 : fs::path(folderOrState);
  if (!fs::exists(statePath)) throw std::runtime_error(statePath.string() + ": no such state file");
  const auto avatars = readAvatarFolder((statePath.parent_path() / "avatars").string(), units);
  const GrainState state = readGrainState(statePath.string());
  std::vector<PlacedGrain> grains;
  for (const GrainPlacement& g : state.grains) {
    const auto it = avatars.find(g.avatarId);
    if (it == avatars.end())
      throw std::runtime_error(statePath.string() + ": names avatar '" + g.avatarId +
                               "', not in the avatars folder");
    grains.push_back({it->second, g.position_m, g.orientation});
  }
  if (grains.empty()) throw std::runtime_error(statePath.string() + ": holds no grain");
  return grains;
}

void writeSpecimen(const std::string& dir, const std::vector<PlacedGrain>& grains,
                   const std::vector<std::string>& ids) {
  if (ids.size() != grains.size()) throw std::invalid_argument("specimen: one id per grain");
  fs::create_directories(fs::path(dir) / "avatars");
  std::set<std::string> written;
  GrainState state;
  for (std::size_t g = 0; g < grains.size(); ++g) {
    if (written.insert(ids[g]).second)
      writeAvatarVdb((fs::path(dir) / "avatars" / (ids[g] + ".vdb")).string(), *grains[g].avatar);
    state.grains.push_back({ids[g], grains[g].position_m, grains[g].orientation});
  }
  writeGrainState((fs::path(dir) / "final_state.txt").string(), state);
}

}  // namespace avatar
