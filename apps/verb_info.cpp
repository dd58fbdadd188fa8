// avatar info: the properties of an avatar file.
#include "cli_args.h"
#include "print_avatar.h"
#include "verbs.h"

#include "avatar/vdb/avatar_io.h"
#include "avatar/vdb/morphology_io.h"

#include <iostream>

namespace avatar::cli {

int runInfo(int argc, char** argv) {
  const Args args(argc, argv, 2, {});
  if (args.positional().size() != 1)
    throw UsageError("give one avatar file (.vdb or morphology .txt)");
  const std::string path = args.positional()[0];
  AvatarMaterial material;
  const bool given = args.has("voxel-size");
  if (given) {
    material.voxelSize_m = args.number("voxel-size", "metres per voxel", true);
    material.density_kg_m3 = args.number("density", "kg/m3", true, 2650.0);
  }
  AvatarPtr avatar;
  if (path.size() > 4 && path.compare(path.size() - 4, 4, ".txt") == 0) {
    AvatarOptions options;
    options.material = material;
    avatar = readMorphology(path, options);
  } else {
    avatar = readAvatarVdb(path, given ? &material : nullptr);
  }
  printAvatar(std::cout, path, *avatar);
  return 0;
}

}  // namespace avatar::cli
