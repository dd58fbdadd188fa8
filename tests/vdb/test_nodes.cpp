#include "avatar/vdb/avatar_builders.h"

#include "../test_helpers.h"

#include <catch2/catch.hpp>

using namespace avatar;

TEST_CASE("surface nodes lie on the surface, keep their spacing and cover the grain", "[vdb]") {
  const AvatarPtr a = makeSphereAvatar(23.0);
  const double spacing = 2.3;  // default D / 10
  const auto nodes = a->nodes();
  // Count: random sequential adsorption of discs of diameter s jams at 54.7 % coverage, i.e.
  // 0.70 A / s^2 nodes on an area A; allow 0.6 to 0.8.
  const double area = M_PI * 23.0 * 23.0;
  CHECK(nodes.size() > 0.6 * area / (spacing * spacing));
  CHECK(nodes.size() < 0.8 * area / (spacing * spacing));
  double minPair = 1e9;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    // On the zero level set of the sampled field: trilinear error (max 0.024 voxel for this sphere,
    // openvdb-facts.md) plus storage rounding (1/512) and node fixed point (1/256).
    CHECK(std::abs(nodes[i].norm() - 11.5) < 0.03);
    for (std::size_t j = i + 1; j < nodes.size(); ++j) minPair = std::min(minPair, double((nodes[i] - nodes[j]).norm()));
  }
  CHECK(minPair >= spacing * 0.98);
  // Coverage: every surface point is within one spacing of some node.
  std::mt19937 rng(3);
  double worst = 0.0;
  for (int s = 0; s < 3000; ++s) {
    const Eigen::Vector3f p = (11.5 * test::randomDirection(rng)).cast<float>();
    double best = 1e9;
    for (const auto& n : nodes) best = std::min(best, double((n - p).norm()));
    worst = std::max(worst, best);
  }
  CHECK(worst < spacing * 1.05);
}

TEST_CASE("node spacing follows the option and the seed makes nodes reproducible", "[vdb]") {
  AvatarOptions o;
  o.nodeSpacing_vox = 1.5f;
  const AvatarPtr a = makeSphereAvatar(15.0, o), b = makeSphereAvatar(15.0, o);
  CHECK(a->nodes() == b->nodes());
  o.seed = 2;
  const AvatarPtr c = makeSphereAvatar(15.0, o);
  CHECK(c->nodes() != a->nodes());
  CHECK(std::abs(double(c->nodeCount()) / double(a->nodeCount()) - 1.0) < 0.1);
}
