// Gravity deposition into a box: grains from an avatar library on a loose lattice above a floor,
// with random orientations, inside four side walls, falling and settling under local damping.
// The classic first stage of a specimen and the LS-DEM core's integration test.
#pragma once

#include "avatar/dem/simulation.h"
#include "avatar/vdb/avatar_builders.h"

#include <cstdint>
#include <functional>
#include <vector>

namespace avatar {

struct BoxDepositionOptions {
  std::size_t grains = 500;
  std::size_t grainsAcross = 8;  ///< lattice sites along x and y: sets the box width
  ContactParameters contact;     ///< grains and walls alike
  ContactMode mode = ContactMode::PerNode;
  bool allowUnstableTimeStep = false;  ///< run even above the critical estimate
  double timeStep_s = 0.0;             ///< 0: the critical estimate (which is conservative)
  double damping = 0.5;                ///< local (non-viscous) damping coefficient
  double gravity_m_s2 = 9.81;
  uint32_t seed = 1;
};

/// The deposition, ready to run: walls named floor, x-, x+, y-, y+ (indices 0..4).
Simulation makeBoxDeposition(const std::vector<AvatarPtr>& library,
                             const BoxDepositionOptions& options);

/// An irregular, star-shaped grain of equivalent diameter about `diameter_vox`: random semi-axes
/// in [0.7, 1] and cubic bumps in random directions (non-convex in places), seeded.
AvatarPtr makeIrregularGrain(double diameter_vox, uint32_t seed, const AvatarOptions& options = {});

}  // namespace avatar
