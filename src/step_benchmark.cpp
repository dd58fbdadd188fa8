#include "avatar/dem/step_benchmark.h"

#include "avatar/dem/box_deposition.h"
#include "avatar/vdb/avatar_builders.h"

#include <chrono>
#include <cmath>
#include <functional>
#include <stdexcept>

namespace avatar {

namespace {

/// Builds with node spacings until the node count is within 1 % of the target (the count goes as
/// spacing^-2, so a few secant steps from the first guess reach it).
AvatarPtr withNodeCount(const std::function<AvatarPtr(float)>& build, float firstSpacing_vox,
                        std::size_t target) {
  float spacing = firstSpacing_vox;
  AvatarPtr a;
  for (int it = 0; it < 6; ++it) {
    a = build(spacing);
    const double ratio = double(a->nodeCount()) / double(target);
    if (std::abs(ratio - 1.0) < 0.01) break;
    spacing *= float(std::sqrt(ratio));
  }
  return a;
}

AvatarOptions benchOptions(int cells, double density_kg_m3) {
  if (cells < 4) throw std::invalid_argument("step benchmark: at least 4 cells across the grain");
  AvatarOptions o;
  o.material.voxelSize_m = 2.0 * kBenchGrainRadius_m / cells;
  o.material.density_kg_m3 = density_kg_m3;
  return o;
}

std::size_t nodeTarget(int cells, std::size_t targetNodes) {
  return targetNodes ? targetNodes : std::size_t(std::lround(M_PI * cells * cells));
}

}  // namespace

AvatarPtr benchSuperellipsoid(int cells, std::size_t targetNodes, double density_kg_m3) {
  AvatarOptions o = benchOptions(cells, density_kg_m3);
  const std::size_t target = nodeTarget(cells, targetNodes);
  const Eigen::Vector3d axes = 0.5 * cells * Eigen::Vector3d(1.0, 0.8, 0.7);
  const float first =
      float(std::sqrt(4.0 * M_PI * std::pow(axes.prod(), 2.0 / 3.0) / (0.9 * double(target))));
  return withNodeCount(
      [&](float spacing) {
        o.nodeSpacing_vox = spacing;
        return makeSuperquadricAvatar(axes, 0.8, 0.8, o);
      },
      first, target);
}

AvatarPtr benchIrregularGrain(int cells, uint32_t seed, std::size_t targetNodes,
                              double density_kg_m3) {
  AvatarOptions o = benchOptions(cells, density_kg_m3);
  const std::size_t target = nodeTarget(cells, targetNodes);
  const double d = 0.8 * cells;
  const float first = float(std::sqrt(M_PI * d * d / (0.9 * double(target))));
  return withNodeCount(
      [&](float spacing) {
        o.nodeSpacing_vox = spacing;
        return makeIrregularGrain(d, seed, o);
      },
      first, target);
}

std::vector<Body> bodiesFromState(const GrainState& state,
                                  const std::map<std::string, AvatarPtr>& avatars, bool distinct) {
  std::vector<Body> bodies;
  bodies.reserve(state.grains.size());
  for (const GrainPlacement& g : state.grains) {
    const auto it = avatars.find(g.avatarId);
    if (it == avatars.end())
      throw std::invalid_argument("state names avatar '" + g.avatarId + "', which was not loaded");
    AvatarPtr a = distinct ? std::make_shared<const Avatar>(*it->second) : it->second;
    bodies.push_back(makeBody(std::move(a), g.position_m, g.orientation));
  }
  return bodies;
}

StepBenchResult timeSteps(Simulation& sim, std::size_t steps) {
  sim.step();
  StepBenchResult r;
  r.grains = sim.bodies().size();
  r.steps = steps;
  double checks = 0.0, touching = 0.0, checked = 0.0;
  const auto start = std::chrono::steady_clock::now();
  for (std::size_t n = 0; n < steps; ++n) {
    sim.step();
    checks += double(sim.statistics().nodeChecks);
    touching += double(sim.statistics().touchingPairs);
    checked += double(sim.statistics().checkedPairs);
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.secondsPerStep = seconds / double(steps);
  r.nodeChecksPerStep = checks / double(steps);
  r.touchingPairs = std::size_t(touching / double(steps) + 0.5);
  r.candidatePairs = sim.statistics().pairs;
  r.checkedPairs = checked / double(steps);
  r.coordination = 2.0 * touching / double(steps) / double(r.grains);
  double nodes = 0.0;
  for (const Body& b : sim.bodies()) nodes += double(b.avatar->nodeCount());
  r.nodesPerGrain = nodes / double(r.grains);
  return r;
}

}  // namespace avatar
