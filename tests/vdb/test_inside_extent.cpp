#include "avatar/dem/box_deposition.h"
#include "avatar/vdb/avatar_builders.h"
#include "avatar/vdb/shape/sand_grains.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

using namespace avatar;

namespace {

/// A sand-like model without a Sand Atlas table: flat and elongated, rough (the diagnosis's
/// Hamburg-like grains reach ~0.5 voxel beyond their nodes' box at the tips).
SandGrainModel roughSandModel() {
  SandGrainModel m;
  m.roughness = 0.15;
  m.ratios = {{0.6, 0.55}, {0.75, 0.7}};
  return m;
}

struct Sampled {
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e9f), hi = Eigen::Vector3f::Constant(-1e9f);
  float radius = 0.f;
  bool any = false;
};

/// Independent computation: the sampler itself on a grid of `step` voxels over the box of the
/// bounding radius (frame coordinates), the extremes of the points it reads inside.
Sampled sampledInside(const Avatar& a, float step) {
  Sampled s;
  const float r = a.boundingRadius_vox() + 1.f;
  const auto acc = std::make_unique<SparseSdf::GrainAccessor>(a.field());  // 160 KB
  for (float z = -r; z <= r; z += step)
    for (float y = -r; y <= r; y += step)
      for (float x = -r; x <= r; x += step) {
        const Eigen::Vector3d p(x, y, z);
        if (a.sampleFrame(*acc, p).phi >= 0.f) continue;
        const Eigen::Vector3f q(x, y, z);
        s.lo = s.lo.cwiseMin(q);
        s.hi = s.hi.cwiseMax(q);
        s.radius = std::max(s.radius, q.norm());
        s.any = true;
      }
  return s;
}

}  // namespace

// What contact culling relies on (narrow_phase.cpp): nothing the sampler reads inside lies
// beyond the avatar's inside box or reach. Tolerances: the bounds may not be below any sampled
// inside point (exact), and may exceed the grid's extremes by at most the bound's slack (0.1
// voxel box, 0.2 radius: inside_extent.h) plus the grid's step.
TEST_CASE("the inside box and reach bound every point the sampler reads inside, tightly", "[vdb]") {
  const float step = 0.1f;
  std::vector<std::pair<std::string, AvatarPtr>> grains = {
      {"sphere D 8", makeSphereAvatar(8.0)},
      {"ellipsoid 6 x 3 x 2", makeEllipsoidAvatar(Eigen::Vector3d(6.0, 3.0, 2.0))},
      {"superquadric", makeSuperquadricAvatar(Eigen::Vector3d(4.0, 3.0, 2.5), 0.3, 0.3)},
      {"irregular", makeIrregularGrain(8.0, 4)}};
  const SandGrainModel sand = roughSandModel();
  for (uint64_t seed : {1, 2, 3, 4})
    grains.emplace_back("sand-like " + std::to_string(seed), makeSandGrain(sand, 8.0, seed));
  for (const auto& [name, a] : grains) {
    INFO(name);
    const Sampled s = sampledInside(*a, step);
    REQUIRE(s.any);
    for (int axis = 0; axis < 3; ++axis) {
      CHECK(s.lo[axis] >= a->insideBoxLo_vox()[axis]);
      CHECK(s.hi[axis] <= a->insideBoxHi_vox()[axis]);
      CHECK(s.lo[axis] - a->insideBoxLo_vox()[axis] <= 0.1f + step);
      CHECK(a->insideBoxHi_vox()[axis] - s.hi[axis] <= 0.1f + step);
    }
    CHECK(s.radius <= a->insideReach_vox());
    CHECK(a->insideReach_vox() - s.radius <= 0.2f + step);
  }
}
