// The periodic packing per node (every penetrating node a contact, what elongated grains need:
// 300 grains of the Hamburg sand's shape never packed with one contact per pair, see
// `avatar-bench diagnose-packing`): it comes to rest at the target pressure under its rest test
// (the mean pressure over the calm window), and the state it returns is static - restarted in a
// fixed cell with the same law, its grains stay where they are and it bears the pressure.
// (These 2:1:1 ellipsoids also pack per pair, in twice the time, and move 17 x more when
// restarted, still within the bounds below.)
#include "avatar/dem/periodic_packing.h"
#include "avatar/dem/simulation.h"
#include "avatar/dem/step_benchmark.h"
#include "avatar/vdb/avatar_builders.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>

using namespace avatar;

namespace {

// Prolate ellipsoids 2:1:1, three sizes: bounding radius 1.26 x the volume-equivalent one (1.7
// with the band). Nodes 1.5 voxels apart (~90 a grain, a quarter of the default): the test's cost.
std::vector<AvatarPtr> prolateGrains(double voxel_m) {
  AvatarOptions ao;
  ao.material.voxelSize_m = voxel_m;
  ao.nodeSpacing_vox = 1.5f;
  std::vector<AvatarPtr> grains;
  for (double s : {0.95, 1.0, 1.05})
    grains.push_back(makeEllipsoidAvatar(s * Eigen::Vector3d(6.0, 3.0, 3.0), ao));
  return grains;
}

SimulationOptions lawOf(ContactMode mode) {
  SimulationOptions so;
  so.contact.normalStiffness_N_m = 1e5;
  so.contact.shearStiffness_N_m = 1e5;
  so.contact.friction = 0.5;
  so.narrowPhase.mode = mode;
  so.damping = {Damping::Kind::NonViscous, 0.4};
  return so;
}

}  // namespace

TEST_CASE("elongated grains packed per node come to rest at the pressure", "[dem][periodic]") {
  const double voxel_m = 3.4e-4 / 8.0;
  const std::vector<AvatarPtr> grains = prolateGrains(voxel_m);
  std::vector<std::string> ids;
  std::map<std::string, AvatarPtr> byId;
  std::vector<Body> probe;
  for (std::size_t k = 0; k < grains.size(); ++k) {
    ids.push_back("e" + std::to_string(k));
    byId[ids.back()] = grains[k];
    probe.push_back(
        makeBody(grains[k], Eigen::Vector3d(double(k), 0, 0), Eigen::Quaterniond::Identity()));
  }
  SimulationOptions law = lawOf(ContactMode::PerNode);
  PeriodicPackingOptions po;
  po.grains = 160;  // the packed cell four of the largest bounding radii across
  po.pressure_Pa = 1e5;
  po.contact = law.contact;
  po.contactMode = ContactMode::PerNode;
  po.timeStep_s = Simulation(probe, law).criticalTimeStep_s();
  po.maxStrainRate_1_s = 50.0;  // the diagnosis's servo
  // Half for the frictionless compaction, which these grains end at its limit short of the
  // pressure (it creeps under the servo: PeriodicPacking::compactionAtRest), half for the
  // friction, which takes it to rest at the pressure in a few hundred steps.
  po.maxSteps = 60000;
  const PeriodicPacking packed = packPeriodic(grains, ids, po);
  INFO("steps " << packed.steps << " pressure " << packed.pressure_Pa << " coordination "
                << packed.coordination << " solid fraction " << packed.solidFraction);
  // The rest test passed before the step limit: the 200-step mean pressure within 2 %.
  CHECK(packed.steps < po.maxSteps);
  CHECK(packed.pressure_Pa == Approx(po.pressure_Pa).epsilon(0.02));
  CHECK(packed.coordination > 3.5);

  // Restarted from the state in a cell held fixed (shear histories start anew, as a reused
  // packing's do): 1,000 steps, ~6e-5 s, in which a grain at 0.1 m/s would move 2 % of D50.
  law.timeStep_s = po.timeStep_s;
  Simulation sim(bodiesFromState(packed.state, byId), law);
  PeriodicCell cell;
  cell.enabled = true;
  cell.size_m = *packed.state.periodicCell_m;
  sim.setPeriodicCell(cell);
  std::vector<Eigen::Vector3d> start;
  for (const Body& b : sim.bodies()) start.push_back(b.position_m);
  double meanPressure = 0.0;
  constexpr int kSteps = 1000;
  for (int n = 0; n < kSteps; ++n) {
    sim.step();
    meanPressure += sim.contactStress_Pa().trace() / 3.0 / kSteps;
  }
  double largest = 0.0, mean = 0.0;
  for (std::size_t n = 0; n < start.size(); ++n) {
    const double moved = (sim.bodies()[n].position_m - start[n]).norm();
    largest = std::max(largest, moved);
    mean += moved / double(start.size());
  }
  const double d50 = grains[1]->equivalentDiameter_vox() * voxel_m;
  INFO("restarted: mean pressure " << meanPressure << " Pa; grains moved " << mean / d50
                                   << " D50 on average, at most " << largest / d50);
  CHECK(meanPressure == Approx(po.pressure_Pa).epsilon(0.1));
  CHECK(mean < 0.01 * d50);
  CHECK(largest < 0.05 * d50);
}
