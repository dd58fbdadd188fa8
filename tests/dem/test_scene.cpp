#include "avatar/dem/scene.h"
#include "avatar/vdb/avatar_builders.h"

#include "../test_helpers.h"

#include <catch2/catch.hpp>

using namespace avatar;

TEST_CASE("phi of a placed grain is the avatar's phi under the rigid motion", "[dem]") {
  AvatarOptions o;
  o.material.voxelSize_m = 2e-5;
  const AvatarPtr a = makeEllipsoidAvatar(Eigen::Vector3d(12, 9, 6), o);
  PlacedGrain g{a, Eigen::Vector3d(1e-3, -2e-3, 5e-4),
                Eigen::Quaterniond(Eigen::AngleAxisd(0.8, Eigen::Vector3d(0, 1, 1).normalized()))};
  // The tip of the long axis (x in the frame, 12 voxels) is on the surface, wherever it moved.
  const Eigen::Vector3d tip = g.position_m + g.orientation * Eigen::Vector3d(12.0 * 2e-5, 0, 0);
  CHECK(std::abs(phiWorld_m(g, tip)) < 0.02 * 2e-5);
  CHECK(phiWorld_m(g, g.position_m + g.orientation * Eigen::Vector3d(11.0 * 2e-5, 0, 0)) ==
        Approx(-1.0 * 2e-5).margin(0.03 * 2e-5));
}

TEST_CASE("a scene grid holds every grain at its place", "[dem]") {
  AvatarOptions o;
  o.material.voxelSize_m = 1e-5;
  const AvatarPtr s = makeSphereAvatar(12.0, o);
  std::vector<PlacedGrain> grains;
  for (int i = 0; i < 3; ++i)
    grains.push_back({s, Eigen::Vector3d(2e-4 * i, 0, 0), Eigen::Quaterniond::Identity()});
  const auto grid = sceneToGrid(grains, 1e-5);
  auto acc = grid->getConstAccessor();
  for (int i = 0; i < 3; ++i) {
    CHECK(acc.getValue(openvdb::Coord(20 * i, 0, 0)) < -2.f);  // centres are inside
    CHECK(acc.getValue(openvdb::Coord(20 * i, 6, 0)) == Approx(0.f).margin(0.02));  // surface
  }
  CHECK(acc.getValue(openvdb::Coord(10, 0, 0)) > 3.f - 1e-3f);  // between the grains: outside
  CHECK(grid->metaValue<int64_t>("grain_count") == 3);
}
