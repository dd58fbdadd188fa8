// avatar demo: the main job until the triaxial test lands. Builds a sphere, an ellipsoid, a
// superquadric and an irregular grain at sand scale (D50 = 0.34 mm, 23 voxels across), writes
// each as .vdb plus a scene of all four, and prints their properties.
#include "cli_args.h"
#include "print_avatar.h"
#include "verbs.h"

#include "avatar/dem/scene.h"
#include "avatar/vdb/avatar_builders.h"
#include "avatar/vdb/avatar_io.h"

#include <cmath>
#include <filesystem>
#include <iostream>

namespace avatar::cli {

int runDemo(int argc, char** argv) {
  const Args args(argc, argv, 2, {});
  const std::string dir = args.text("o", "avatar-demo");
  std::filesystem::create_directories(dir);
  AvatarOptions options;
  options.material.voxelSize_m = 0.34e-3 / 23.0;
  const double d = 23.0;
  std::vector<std::pair<std::string, AvatarPtr>> avatars;
  avatars.emplace_back("sphere", makeSphereAvatar(d, options));
  avatars.emplace_back("ellipsoid", makeEllipsoidAvatar(Eigen::Vector3d(14, 11, 8), options));
  avatars.emplace_back("superquadric",
                       makeSuperquadricAvatar(Eigen::Vector3d(13, 11, 9), 0.6, 0.8, options));
  avatars.emplace_back(
      "irregular", makeStarShapedAvatar(
                       [](const Eigen::Vector3d& u) {
                         return 11.0 *
                                (1.0 + 0.12 * std::sin(3.0 * u.x() + 1.0) * std::cos(2.0 * u.y()) +
                                 0.08 * u.z() * u.z());
                       },
                       options));
  std::vector<PlacedGrain> scene;
  for (std::size_t i = 0; i < avatars.size(); ++i) {
    const std::string path = dir + "/" + avatars[i].first + ".vdb";
    writeAvatarVdb(path, *avatars[i].second);
    printAvatar(std::cout, path, *avatars[i].second);
    PlacedGrain g;
    g.avatar = avatars[i].second;
    g.position_m = Eigen::Vector3d(0.4e-3 * double(i), 0.0, 0.0);
    g.orientation = Eigen::Quaterniond(
        Eigen::AngleAxisd(0.5 * double(i), Eigen::Vector3d(1, 1, 0).normalized()));
    scene.push_back(g);
  }
  writeSceneVdb(dir + "/scene.vdb", scene, options.material.voxelSize_m);
  std::cout << "wrote " << avatars.size() << " avatars and " << dir << "/scene.vdb\n";
  return 0;
}

}  // namespace avatar::cli
