// avatar build: one avatar from an analytic shape, a mesh or a morphology file.
#include "cli_args.h"
#include "print_avatar.h"
#include "verbs.h"

#include "avatar/vdb/avatar_builders.h"
#include "avatar/vdb/avatar_io.h"
#include "avatar/vdb/mesh_io.h"
#include "avatar/vdb/morphology_io.h"

#include <iostream>

namespace avatar::cli {

namespace {

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

int runBuild(int argc, char** argv) {
  const Args args(argc, argv, 2, {});
  const std::string out = args.text("o");
  if (!endsWith(out, ".vdb") && !endsWith(out, ".txt"))
    throw UsageError("-o must end in .vdb (avatar file) or .txt (morphology text)");
  AvatarOptions options;
  options.material.voxelSize_m = args.number("voxel-size", "metres per voxel", true);
  options.material.density_kg_m3 = args.number("density", "kg/m3", true, 2650.0);
  options.nodeSpacing_vox = float(args.number("node-spacing", "voxels", true, 0.0));
  options.seed = uint32_t(args.number("seed", "integer", false, 1.0));
  AvatarPtr avatar;
  if (args.has("sphere")) {
    avatar = makeSphereAvatar(args.number("sphere", "diameter in voxels", true), options);
  } else if (args.has("ellipsoid")) {
    const auto a = args.numbers("ellipsoid", 3, "semi-axes in voxels");
    avatar = makeEllipsoidAvatar(Eigen::Vector3d(a[0], a[1], a[2]), options);
  } else if (args.has("superquadric")) {
    const auto a = args.numbers("superquadric", 5, "semi-axes in voxels, then exponents e1 e2");
    avatar = makeSuperquadricAvatar(Eigen::Vector3d(a[0], a[1], a[2]), a[3], a[4], options);
  } else if (args.has("mesh")) {
    const double unit_m =
        args.number("mesh-unit-m", "metres per mesh unit", true, options.material.voxelSize_m);
    avatar =
        makeMeshAvatar(readMesh(args.text("mesh"), unit_m / options.material.voxelSize_m), options);
  } else if (args.has("morphology")) {
    avatar = readMorphology(args.text("morphology"), options);
  } else {
    throw UsageError("give a shape: --sphere, --ellipsoid, --superquadric, --mesh or --morphology");
  }
  if (endsWith(out, ".vdb"))
    writeAvatarVdb(out, *avatar);
  else
    writeMorphology(out, *avatar);
  printAvatar(std::cout, out, *avatar);
  return 0;
}

}  // namespace avatar::cli
