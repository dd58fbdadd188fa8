// 500 irregular grains deposited in a box come to rest: kinetic energy below a threshold, no grain
// escapes, the largest overlap below 2 % of a diameter, and the floor carries the weight.
#include "avatar/dem/box_deposition.h"

#include <catch2/catch.hpp>

using namespace avatar;

TEST_CASE("500 irregular grains deposited in a box come to rest", "[dem][slow]") {
  AvatarOptions ao;
  ao.material.voxelSize_m = 1e-4;  // D = 1.2 mm grains
  std::vector<AvatarPtr> library;
  for (uint32_t s = 1; s <= 8; ++s) library.push_back(makeIrregularGrain(12.0, s, ao));
  BoxDepositionOptions o;
  o.grains = 500;
  o.contact.normalStiffness_N_m = 20.0;  // per node: overlaps near 0.5 % of a diameter
  o.contact.shearStiffness_N_m = 15.0;
  o.contact.friction = 0.5;
  o.grainsAcross = 10;  // five layers
  o.damping = 0.7;
  Simulation sim = makeBoxDeposition(library, o);
  double weight = 0.0, diameter = 0.0;
  for (const Body& b : sim.bodies()) {
    weight += b.mass_kg * o.gravity_m_s2;
    diameter = std::max(diameter, b.avatar->equivalentDiameter_vox() * b.avatar->voxelSize_m());
  }
  const double top = sim.bodies().back().position_m.z();
  // At rest: kinetic energy under 1e-6 of the weight times a diameter, for 200 steps running,
  // within 30,000 steps (1.6 s of fall and settling; rest comes near 16,000).
  const double threshold = 1e-6 * weight * diameter;
  std::size_t calm = 0, steps = 0;
  while (calm < 200 && steps < 30000) {
    sim.step();
    ++steps;
    calm = sim.kineticEnergy_J() < threshold ? calm + 1 : 0;
  }
  INFO("steps " << steps << ", time step " << sim.options().timeStep_s << " s");
  CHECK(calm >= 200);
  const double width = sim.walls()[2].point_m.x();
  double largestOverlap = 0.0;
  for (const Body& b : sim.bodies()) {
    const Eigen::Vector3d& p = b.position_m;
    const bool inside =
        p.x() > 0 && p.x() < width && p.y() > 0 && p.y() < width && p.z() > 0 && p.z() < top;
    CHECK(inside);
  }
  for (const ContactOutput& c : sim.contacts())
    largestOverlap = std::max(largestOverlap, c.overlap_m);
  CHECK(largestOverlap < 0.02 * diameter);
  // Nodes whose stencil reaches past the stored band (thin parts of a grain, not deep overlaps)
  // stay rare.
  CHECK(sim.statistics().deepNodes <= sim.statistics().contacts / 100);
  // The floor carries the whole weight (side walls are frictional, so allow 5 % of arching).
  CHECK(-sim.wallForce_N(0).z() == Approx(weight).epsilon(0.05));
}
