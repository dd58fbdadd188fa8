// The step benchmark's assembly and measurement, shared by `avatar step-bench` and bench/: the
// superellipsoid of the Yade LevelSet reference (half-axes R (1, 0.8, 0.7), exponents 0.8, R =
// 1 cm), and timing of N steps of an assembly at rest.
#pragma once

#include "avatar/dem/membrane.h"
#include "avatar/dem/simulation.h"
#include "avatar/dem/state_io.h"

#include <map>
#include <memory>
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

/// A triaxial specimen the size of the 2018 study cut from a dense periodic packing: the packing
/// tiled, the `grains` grains nearest the axis of a cylinder twice as tall as wide kept, a
/// membrane of about `membraneSpheres` spheres around them under `pressure_Pa` (its forces as the
/// simulation's external forces), plane platens on the ends. For per-step cost at a realistic
/// contact density.
struct MembraneSpecimen {
  std::unique_ptr<Membrane> membrane;
  std::unique_ptr<Simulation> simulation;
  double pressure_Pa = 0.0;
};
MembraneSpecimen membraneSpecimen(const GrainState& periodic,
                                  const std::map<std::string, AvatarPtr>& avatars,
                                  std::size_t grains, std::size_t membraneSpheres,
                                  const SimulationOptions& options, double pressure_Pa);

/// Runs one warm-up step (broad phase, first contacts), then times `steps` steps.
StepBenchResult timeSteps(Simulation& sim, std::size_t steps);

}  // namespace avatar
