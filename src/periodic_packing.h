// Dense packings in a periodic cell, for benchmarks and element tests: grains on a loose lattice
// with random orientations, compressed isotropically by the stress servo without friction (which
// packs densely; a compaction friction packs looser), then held at the target pressure with
// friction until at rest.
#pragma once

#include "avatar/dem/contact_model.h"
#include "avatar/dem/narrow_phase.h"
#include "avatar/dem/state_io.h"
#include "avatar/vdb/avatar.h"

#include <array>
#include <cstdint>
#include <iosfwd>

namespace avatar {

struct PeriodicPackingOptions {
  std::size_t grains = 2000;
  double pressure_Pa = 1e4;         ///< isotropic target stress (compression > 0)
  ContactParameters contact;        ///< friction used after the compression
  double compactionFriction = 0.0;  ///< friction during the compression: 0 packs densest
  /// > 0: after the compression, the friction is lowered step by step under the servo until
  /// the porosity falls to this (a packing's porosity falls monotonically as its friction is
  /// lowered, while one compaction friction packs +-0.015 from seed to seed at 100 grains).
  /// Compact with a friction that packs looser than the target; a packing already denser is
  /// kept as it is.
  double targetPorosity = 0.0;
  double timeStep_s = 4.14e-5;
  double maxStrainRate_1_s = 2.0;
  /// PerPair (one contact at the deepest point, spheres in closed form) or PerNode (every
  /// penetrating node, the thesis's LS-DEM). Elongated grains need PerNode: per pair the packing
  /// stays agitated (300 Hamburg-sand-like grains: 10 x the kinetic energy of spheres,
  /// coordination 1-3, 100 kPa not held; the same at 0.7 of the time step), likely as the one
  /// point jumps between the ends of a side-by-side overlap and its moment rocks the grains. Per
  /// node the stress steps as nodes touch and part (+-2 % at a few hundred grains), so its rest
  /// test looks at the mean stress over the calm window.
  ContactMode contactMode = ContactMode::PerPair;
  std::size_t maxSteps = 20000;
  uint32_t seed = 1;
  std::ostream* progress = nullptr;
};

struct PeriodicPacking {
  GrainState state;           ///< cell and grains
  double coordination = 0.0;  ///< 2 x touching pairs / grains
  double solidFraction = 0.0;
  double pressure_Pa = 0.0;  ///< mean contact stress reached
  std::size_t steps = 0;
  /// The compaction (at the compaction friction) came to rest at the pressure; false: it ended
  /// at its step limit (half of maxSteps) and the loading friction took it the rest of the way,
  /// so its porosity is not the compaction friction's (300 Hamburg-like grains per node,
  /// frictionless: 0.341 at 50,000 steps, 0.329 at rest after 70,000; below the loading
  /// friction it is looser, above it may be denser).
  bool compactionAtRest = false;
};

/// Packs `options.grains` grains in a cubic periodic cell, grain n of avatars[n % size] with id
/// ids[n % size] (one id per avatar).
PeriodicPacking packPeriodic(const std::vector<AvatarPtr>& avatars,
                             const std::vector<std::string>& ids,
                             const PeriodicPackingOptions& options);

/// Repeats a periodic state tiles[0] x tiles[1] x tiles[2] times (still periodic).
GrainState tilePeriodic(const GrainState& state, const std::array<int, 3>& tiles);

/// Near-cubic tile counts whose product is `copies`.
std::array<int, 3> tileCounts(int copies);

}  // namespace avatar
