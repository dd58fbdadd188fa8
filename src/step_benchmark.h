// The step benchmark's assembly and measurement, shared by `avatar step-bench` and bench/: the
// superellipsoid of the Yade LevelSet reference (half-axes R (1, 0.8, 0.7), exponents 0.8, R =
// 1 cm), and timing of N steps of an assembly at rest.
#pragma once

#include "avatar/dem/simulation.h"
#include "avatar/dem/state_io.h"

#include <map>
#include <string>

namespace avatar {

/// Largest half-axis of the reference superellipsoid, metres.
constexpr double kBenchGrainRadius_m = 0.01;

/// The reference grain at `cells` voxels across its largest axis with about `targetNodes` surface
/// nodes (0: pi cells^2, which gives Yade's 314 at 10 cells and 1257 at 20).
AvatarPtr benchSuperellipsoid(int cells, std::size_t targetNodes = 0,
                              double density_kg_m3 = 2650.0);
/// An irregular grain (makeIrregularGrain, seeded) of about the same size: equivalent diameter
/// 0.8 x `cells` voxels of 2 cm / cells, node count as above.
AvatarPtr benchIrregularGrain(int cells, uint32_t seed, std::size_t targetNodes = 0,
                              double density_kg_m3 = 2650.0);

/// Bodies for a state, avatars looked up by id (throws naming a missing id). `distinct`: every
/// grain gets its own copy of its avatar (as imaged grains would), else grains share.
std::vector<Body> bodiesFromState(const GrainState& state,
                                  const std::map<std::string, AvatarPtr>& avatars,
                                  bool distinct = false);

struct StepBenchResult {
  std::size_t grains = 0, steps = 0, touchingPairs = 0, candidatePairs = 0;
  double nodesPerGrain = 0.0;
  double secondsPerStep = 0.0;
  double nodeChecksPerStep = 0.0;
  double coordination = 0.0;
  double checkedPairs = 0.0;  ///< per step: pairs not skipped by their clearance
};

/// Runs one warm-up step (broad phase, first contacts), then times `steps` steps.
StepBenchResult timeSteps(Simulation& sim, std::size_t steps);

}  // namespace avatar
