#include "avatar/imaging/labels_to_avatars.h"

#include <catch2/catch.hpp>

using namespace avatar;

TEST_CASE("labelled voxel spheres become avatars at their centres", "[imaging]") {
  LabelVolume vol;
  vol.dims = Eigen::Vector3i(60, 34, 34);
  vol.voxelSize_m = 1e-5;
  vol.labels.assign(std::size_t(vol.dims.prod()), 0);
  const Eigen::Vector3d centre[2] = {{16.3, 16.6, 17.1}, {43.7, 17.2, 16.4}};
  const double r = 10.0;
  std::size_t count[2] = {0, 0};
  for (int k = 0; k < 34; ++k)
    for (int j = 0; j < 34; ++j)
      for (int i = 0; i < 60; ++i)
        for (int g = 0; g < 2; ++g)
          if ((Eigen::Vector3d(i, j, k) - centre[g]).norm() <= r) {
            vol.labels[std::size_t(i) + 60u * (std::size_t(j) + 34u * std::size_t(k))] = 7 + g;
            ++count[g];
          }
  const auto grains = avatarsFromLabels(vol);
  REQUIRE(grains.size() == 2);
  for (int g = 0; g < 2; ++g) {
    CHECK(grains[std::size_t(g)].label == 7 + g);
    // The 0.5 iso-surface of a voxelised ball encloses about its voxel count.
    CHECK(grains[std::size_t(g)].grain.avatar->volume_vox3() ==
          Approx(double(count[g])).epsilon(0.03));
    CHECK((grains[std::size_t(g)].grain.position_m / vol.voxelSize_m - centre[g]).norm() < 0.2);
    CHECK(grains[std::size_t(g)].grain.avatar->voxelSize_m() == 1e-5);
  }
  LabelVolume empty = vol;
  std::fill(empty.labels.begin(), empty.labels.end(), 0);
  CHECK_THROWS_WITH(avatarsFromLabels(empty), Catch::Contains("no grain"));
}
