// The contact's batched node transform (four nodes per lane set) against the node-at-a-time one
// it replaced, bit for bit, and against the same transform in double; and the avatar's runs of
// nodes (by coordinate, the last padded) against its nodes one by one.
#include "dem_fixtures.h"

#include "avatar/dem/cluster_transform.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

#include <catch2/catch.hpp>

using namespace avatar;

namespace {
constexpr unsigned kRun = unsigned(Avatar::kClusterSize);

bool sameBits(float a, float b) { return std::memcmp(&a, &b, sizeof(float)) == 0; }
}  // namespace

TEST_CASE("a cluster's batched node transform is the node-at-a-time one bit for bit",
          "[dem][contact]") {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> coordinate(-10 * 128, 10 * 128);  // within 10 voxels
  std::uniform_real_distribution<float> unit(-1.f, 1.f);
  std::size_t kept = 0, culled = 0, onBoundary = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    int16_t nodes[3 * kRun];
    for (int16_t& q : nodes) q = int16_t(coordinate(rng));
    const Eigen::Vector3f axis = Eigen::Vector3f(unit(rng), unit(rng), unit(rng)).normalized();
    ClusterCull cull;
    // A rotation times the two grains' voxel ratio, as the narrow phase builds it.
    cull.rotation =
        Eigen::AngleAxisf(3.f * unit(rng), axis).toRotationMatrix() * (1.f + 0.3f * unit(rng));
    cull.shift = Eigen::Vector3f(unit(rng), unit(rng), unit(rng)) * 5.f;
    const float reach = 10.f + 8.f * unit(rng);
    cull.reach = reach;
    cull.boxLo =
        Eigen::Vector3f(unit(rng), unit(rng), unit(rng)) * 5.f - Eigen::Vector3f::Constant(8.f);
    cull.boxHi =
        cull.boxLo + Eigen::Vector3f(unit(rng) + 1.f, unit(rng) + 1.f, unit(rng) + 1.f) * 10.f;
    const unsigned count = 1u + unsigned(trial) % kRun;
    float x[kRun], y[kRun], z[kRun], xs[kRun], ys[kRun], zs[kRun];
    const uint32_t keepScalar = transformClusterScalar(nodes, count, cull, xs, ys, zs);
    if (trial % 4 == 3) {
      // Ties: a box face exactly through a node (kept: the comparisons are strict), the sphere
      // through it to rounding.
      const unsigned i = unsigned(trial / 4) % count;
      cull.boxHi.x() = xs[i];
      cull.boxLo.y() = ys[i];
      cull.reach = std::sqrt(xs[i] * xs[i] + (ys[i] * ys[i] + zs[i] * zs[i]));
      ++onBoundary;
    }
    const uint32_t keepReference = transformClusterScalar(nodes, count, cull, xs, ys, zs);
    const uint32_t keep = transformCluster(nodes, count, cull, x, y, z);
    REQUIRE(keep == keepReference);
    REQUIRE((keep >> count) == 0u);
    if (trial % 4 != 3) REQUIRE(keepScalar == keepReference);
    for (unsigned i = 0; i < count; ++i) {
      REQUIRE(sameBits(x[i], xs[i]));
      REQUIRE(sameBits(y[i], ys[i]));
      REQUIRE(sameBits(z[i], zs[i]));
      // Independently, in double: the position to float rounding, and the cull wherever the
      // node is not within rounding of a boundary.
      const Eigen::Vector3d node =
          Eigen::Vector3d(nodes[i], nodes[kRun + i], nodes[2 * kRun + i]) / 128.0;
      const Eigen::Vector3d p = cull.rotation.cast<double>() * node + cull.shift.cast<double>();
      REQUIRE((p - Eigen::Vector3d(x[i], y[i], z[i])).norm() < 1e-4);
      const double margin = std::min({std::abs(p.norm() - double(cull.reach)),
                                      (p - cull.boxLo.cast<double>()).cwiseAbs().minCoeff(),
                                      (p - cull.boxHi.cast<double>()).cwiseAbs().minCoeff()});
      if (margin > 1e-3) {
        const bool inside = p.norm() <= double(cull.reach) &&
                            (p.array() >= cull.boxLo.cast<double>().array()).all() &&
                            (p.array() <= cull.boxHi.cast<double>().array()).all();
        REQUIRE(inside == (((keep >> i) & 1u) != 0u));
      }
      ((keep >> i) & 1u ? kept : culled) += 1;
    }
  }
  // Both outcomes were exercised, and the ties.
  CHECK(kept > 500);
  CHECK(culled > 1000);
  CHECK(onBoundary == 500);
}

TEST_CASE("a run's distance beyond the sphere and the box is the scalar's and bounds its nodes",
          "[dem][contact]") {
  std::mt19937 rng(17);
  std::uniform_real_distribution<float> unit(-1.f, 1.f);
  std::size_t beyond = 0, within = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const std::size_t count = 1 + std::size_t(trial) % 70;  // chunks of four and a tail
    std::vector<Eigen::Vector4f> clusters(count);
    for (Eigen::Vector4f& c : clusters)
      c = Eigen::Vector4f(8.f * unit(rng), 8.f * unit(rng), 8.f * unit(rng), 1.5f + unit(rng));
    const float scale = 1.f + 0.3f * unit(rng);
    const Eigen::Matrix3f rotation =
        Eigen::AngleAxisf(3.f * unit(rng),
                          Eigen::Vector3f(unit(rng), unit(rng), unit(rng)).normalized())
            .toRotationMatrix();
    const ClusterCull cull{
        rotation * scale, Eigen::Vector3f(unit(rng), unit(rng), unit(rng)) * 8.f,
        6.f + 3.f * unit(rng),
        Eigen::Vector3f(-6.f, -5.f, -4.f) + Eigen::Vector3f(unit(rng), unit(rng), unit(rng)),
        Eigen::Vector3f(4.f, 5.f, 6.f) + Eigen::Vector3f(unit(rng), unit(rng), unit(rng))};
    std::vector<float> far(count), farScalar(count);
    clusterDistances(clusters.data(), count, cull, scale, far.data());
    clusterDistancesScalar(clusters.data(), count, cull, scale, farScalar.data());
    for (std::size_t c = 0; c < count; ++c) {
      REQUIRE(sameBits(far[c], farScalar[c]));
      // In double: the distance of the carried-over centre, less the scaled radius.
      const Eigen::Vector3d p =
          (rotation * scale).cast<double>() * clusters[c].head<3>().cast<double>() +
          cull.shift.cast<double>();
      const Eigen::Vector3d lo = cull.boxLo.cast<double>(), hi = cull.boxHi.cast<double>();
      const auto distance = [&](const Eigen::Vector3d& q) {
        return std::max(q.norm() - double(cull.reach),
                        (lo - q).cwiseMax(q - hi).cwiseMax(0.0).norm());
      };
      REQUIRE(std::abs(double(far[c]) - (distance(p) - double(scale * clusters[c].w()))) < 1e-4);
      // Every point of the run's sphere is at least that far (what skipping the run relies on).
      for (int k = 0; k < 20; ++k) {
        const Eigen::Vector3d offset =
            Eigen::Vector3d(unit(rng), unit(rng), unit(rng)).normalized() * clusters[c].w() *
            std::abs(unit(rng));
        const Eigen::Vector3d q =
            (rotation * scale).cast<double>() * (clusters[c].head<3>().cast<double>() + offset) +
            cull.shift.cast<double>();
        REQUIRE(distance(q) >= double(far[c]) - 1e-4);
      }
      (far[c] > 0.f ? beyond : within) += 1;
    }
  }
  CHECK(beyond > 500);
  CHECK(within > 500);
}

TEST_CASE("an avatar's runs of nodes hold its nodes by coordinate, the last run padded",
          "[dem][contact]") {
  const AvatarPtr a = test::sphereAvatar(13);
  const std::size_t count = a->nodeCount();
  REQUIRE(count % kRun != 0);  // the padding is exercised
  REQUIRE(a->nodeClusters().size() == (count + kRun - 1) / kRun);
  for (std::size_t c = 0; c < a->nodeClusters().size(); ++c) {
    const int16_t* run = a->clusterNodes(c);
    for (unsigned i = 0; i < kRun; ++i) {
      const std::size_t n = std::min(c * kRun + i, count - 1);  // beyond the end: the last node
      const Eigen::Vector3f fromRun =
          Eigen::Vector3f(run[i], run[kRun + i], run[2 * kRun + i]) * Avatar::kNodeStep_vox;
      REQUIRE(fromRun == a->node(n));
    }
  }
  // Built again from its nodes moved by less than half the fixed point's step: the same nodes,
  // each within half a step of what it was given.
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> jitter(-0.45f * Avatar::kNodeStep_vox,
                                               0.45f * Avatar::kNodeStep_vox);
  std::vector<Eigen::Vector3f> moved = a->nodes();
  for (Eigen::Vector3f& p : moved) p += Eigen::Vector3f(jitter(rng), jitter(rng), jitter(rng));
  const Avatar copy(a->field(), a->originIndex(), moved, a->material());
  REQUIRE(copy.nodeCount() == count);
  for (std::size_t n = 0; n < count; ++n) {
    REQUIRE(copy.node(n) == a->node(n));
    REQUIRE((copy.node(n) - moved[n]).cwiseAbs().maxCoeff() <= 0.5f * Avatar::kNodeStep_vox);
  }
}
