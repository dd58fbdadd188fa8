#include "avatar/vdb/sparse_sdf.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <memory>
#include <random>

using namespace avatar;

namespace {
DenseSdf sphereDense(double r, int half, double off) {
  DenseSdf d(Eigen::Vector3i::Constant(-half), Eigen::Vector3i::Constant(2 * half + 1), 0.f);
  for (int k = -half; k <= half; ++k)
    for (int j = -half; j <= half; ++j)
      for (int i = -half; i <= half; ++i)
        d.at(i, j, k) = float(std::sqrt((i - off) * (i - off) + j * j + (k + off) * (k + off)) - r);
  return d;
}
}  // namespace

TEST_CASE("sparse SDF stores every band voxel to 1/512 voxel", "[vdb]") {
  const DenseSdf dense = sphereDense(11.5, 18, 0.3);
  const SparseSdf f = SparseSdf::fromDense(dense);
  int bandVoxels = 0, missing = 0;
  double maxErr = 0.0;
  for (int k = -18; k <= 18; ++k)
    for (int j = -18; j <= 18; ++j)
      for (int i = -18; i <= 18; ++i) {
        const float exact = dense.at(i, j, k);
        float v;
        const bool stored = f.value(i, j, k, v);
        if (exact < -f.band().interior_vox || exact > f.band().exterior_vox) {
          // Beyond the band only the sign must survive.
          CHECK((v < 0.f) == (exact < 0.f));
          continue;
        }
        ++bandVoxels;
        if (!stored) ++missing;
        else maxErr = std::max(maxErr, double(std::abs(v - exact)));
      }
  CHECK(bandVoxels > 5000);
  CHECK(missing == 0);
  // Rounding to a 1/256 grid: at most half a step.
  CHECK(maxErr <= 0.5 / 256.0 + 1e-6);
}

TEST_CASE("sparse SDF is much smaller than a dense box at D = 23", "[vdb]") {
  const SparseSdf f = SparseSdf::fromDense(sphereDense(11.5, 18, 0.0));
  const std::size_t denseFloatBytes = std::size_t(26 * 26 * 26) * sizeof(float);  // tight box
  CHECK(f.memoryBytes() < 16000);
  CHECK(f.memoryBytes() * 4 < denseFloatBytes * 2);
}

TEST_CASE("sparse SDF bytes round trip exactly and reject corruption", "[vdb]") {
  const SparseSdf f = SparseSdf::fromDense(sphereDense(7.0, 12, 0.1));
  const std::vector<uint8_t> bytes = f.toBytes();
  CHECK(SparseSdf::fromBytes(bytes) == f);
  CHECK(SparseSdf::fromBytes(bytes).toBytes() == bytes);
  std::vector<uint8_t> truncated(bytes.begin(), bytes.end() - 10);
  CHECK_THROWS_WITH(SparseSdf::fromBytes(truncated), Catch::Contains("truncated"));
  std::vector<uint8_t> badMagic = bytes;
  badMagic[0] ^= 0xFF;
  CHECK_THROWS_WITH(SparseSdf::fromBytes(badMagic), Catch::Contains("magic"));
}

TEST_CASE("sparse SDF refuses NaN values and bad bands", "[vdb]") {
  DenseSdf d = sphereDense(5.0, 9, 0.0);
  d.at(0, 0, 5) = std::nanf("");
  CHECK_THROWS_WITH(SparseSdf::fromDense(d), Catch::Contains("NaN"));
  BandWidth bad;
  bad.interior_vox = 0.f;
  CHECK_THROWS(SparseSdf::fromDense(sphereDense(5.0, 9, 0.0), bad));
}

TEST_CASE("the cached accessors return exactly the per-voxel samples", "[vdb]") {
  // Same formulas, three fetch paths: the patch accessor's resolved sub-bricks (plane + residual),
  // the grain accessor's decoded sub-bricks, and value() per voxel. Random points thrash both
  // caches (evictions, reloads); the repeat pass samples through warm slots.
  const SparseSdf f = SparseSdf::fromDense(sphereDense(9.5, 16, 0.21));
  SparseSdf::Accessor patch(f);
  auto grain = std::make_unique<SparseSdf::GrainAccessor>(f);
  std::mt19937 rng(2);
  std::uniform_real_distribution<float> u(-14.f, 14.f);
  std::vector<Eigen::Vector3f> points;
  for (int s = 0; s < 20000; ++s) points.emplace_back(u(rng), u(rng), u(rng));
  int flagged = 0;
  for (int pass = 0; pass < 2; ++pass)
    for (const Eigen::Vector3f& p : points) {
      const PhiGrad b = f.sampleByValue(p.x(), p.y(), p.z());
      for (const PhiGrad& a : {patch.sample(p.x(), p.y(), p.z()), grain->sample(p.x(), p.y(), p.z())}) {
        REQUIRE(a.phi == b.phi);
        for (int c = 0; c < 3; ++c) REQUIRE(a.grad[c] == b.grad[c]);
        REQUIRE(a.outsideBand == b.outsideBand);
      }
      float nearest = 0.f;
      f.value(int(std::floor(p.x() + 0.5f)), int(std::floor(p.y() + 0.5f)), int(std::floor(p.z() + 0.5f)), nearest);
      REQUIRE(patch.nearestValue(p.x(), p.y(), p.z()) == nearest);
      REQUIRE(grain->nearestValue(p.x(), p.y(), p.z()) == nearest);
      flagged += b.outsideBand;
    }
  CHECK(flagged > 2000);  // the points cover deep, far and off-grid samples too
  CHECK(flagged < 38000);
}

TEST_CASE("the stored-block screen never hides a real sample", "[vdb]") {
  // anyBlockStored(lo, hi) false must mean no real (unflagged) sample has its nearest voxels in
  // the box: callers skip such boxes without sampling them. Points of random offset from the
  // grid: the screen of grain_tracking.cpp's images fit.
  const SparseSdf f = SparseSdf::fromDense(sphereDense(9.5, 16, 0.21));
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-16.f, 16.f);
  int real = 0, screenedOut = 0;
  for (int s = 0; s < 20000; ++s) {
    const Eigen::Vector3f p(u(rng), u(rng), u(rng));
    const Eigen::Vector3i below = p.array().floor().cast<int>();
    const bool stored = f.anyBlockStored(below, below + Eigen::Vector3i::Ones());
    const PhiGrad sample = f.sampleByValue(p.x(), p.y(), p.z());
    float nearest = 0.f;
    const bool nearestReal =
        f.value(int(std::lround(p.x())), int(std::lround(p.y())), int(std::lround(p.z())), nearest);
    if (!sample.outsideBand) {
      ++real;
      REQUIRE(stored);
      // The one-lookup screen of grain tracking: a real sample has a real nearest voxel, within
      // half a voxel diagonal (x 1.1) of its value.
      REQUIRE(nearestReal);
      REQUIRE(std::abs(nearest - sample.phi) <= 0.96f);
    }
    screenedOut += !stored;
  }
  CHECK(real > 1000);
  CHECK(screenedOut > 5000);  // the screen does cull: the sphere's inside and the far corners
  CHECK_FALSE(f.anyBlockStored(Eigen::Vector3i::Constant(40), Eigen::Vector3i::Constant(50)));
  CHECK_FALSE(
      f.anyBlockStored(Eigen::Vector3i::Constant(0), Eigen::Vector3i::Constant(2)));  // deep inside
  CHECK(f.anyBlockStored(Eigen::Vector3i::Constant(-16), Eigen::Vector3i::Constant(16)));
}
