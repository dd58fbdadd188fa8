// The periodic cell: contacts through the boundary, the contact stress against a closed form, and
// the stress servo of a simple cubic lattice reaching its target with the overlap k_n delta = s
// a^2.
#include "dem_fixtures.h"

#include <catch2/catch.hpp>

using namespace avatar;

namespace {

PeriodicCell cube(double side_m) {
  PeriodicCell c;
  c.enabled = true;
  c.size_m = Eigen::Vector3d::Constant(side_m);
  return c;
}

}  // namespace

TEST_CASE("two spheres touching through the periodic boundary: k_n overlap and the contact stress",
          "[dem][periodic]") {
  const AvatarPtr s = test::sphereAvatar(46);
  const double d = s->equivalentDiameter_vox() * s->voxelSize_m(), overlap = 0.4 * s->voxelSize_m();
  const double side = 2.5 * d;
  SimulationOptions o;
  o.contact.normalStiffness_N_m = 1e3;
  o.contact.tangentialLaw = "none";
  o.narrowPhase.mode = ContactMode::PerPair;
  o.timeStep_s = 1e-8;
  // A near x = 0, B near x = side: they touch through the boundary at distance d - overlap.
  const double xa = 0.3 * d;
  Simulation sim({makeBody(s, Eigen::Vector3d(xa, 0.5 * side, 0.5 * side)),
                  makeBody(s, Eigen::Vector3d(xa - (d - overlap) + side, 0.5 * side, 0.5 * side))},
                 o);
  sim.setPeriodicCell(cube(side));
  sim.step();
  const double f = o.contact.normalStiffness_N_m * overlap;
  // A's image neighbour is on its -x side, so A is pushed towards +x.
  CHECK(sim.force_N(0).x() == Approx(f).epsilon(0.01));
  CHECK(sim.force_N(1).x() == Approx(-f).epsilon(0.01));
  // sigma_xx = F (d - overlap) / V, compression positive; the other components vanish.
  const Eigen::Matrix3d sigma = sim.contactStress_Pa();
  CHECK(sigma(0, 0) == Approx(f * (d - overlap) / std::pow(side, 3)).epsilon(0.01));
  CHECK(std::abs(sigma(1, 1)) < 1e-3 * sigma(0, 0));
  CHECK(std::abs(sigma(0, 1)) < 1e-3 * sigma(0, 0));
}

TEST_CASE("stress servo: an FCC lattice reaches the target with k_n delta = sigma a^2 / (2 sqrt 2)",
          "[dem][periodic]") {
  // Face-centred cubic (stable without friction): 12 contacts per sphere along <110>, sphere
  // volume a^3 / sqrt 2 at contact spacing a, so sigma = 2 sqrt(2) k_n delta / a^2 on every axis.
  const AvatarPtr s = test::sphereAvatar(16);
  const double d = s->equivalentDiameter_vox() * s->voxelSize_m();
  SimulationOptions o;
  o.contact.normalStiffness_N_m = 1e3;
  o.contact.tangentialLaw = "none";
  o.narrowPhase.mode = ContactMode::PerPair;
  o.damping = {Damping::Kind::Viscous, 1e4};
  std::vector<Body> bodies;
  const int n = 2;
  const double cubic0 = std::sqrt(2.0) * 1.005 * d;  // unit cell side: spheres just apart
  const Eigen::Vector3d basis[4] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        for (const Eigen::Vector3d& b : basis)
          bodies.push_back(
              makeBody(s, cubic0 * (Eigen::Vector3d(i + 0.25, j + 0.25, k + 0.25) + b)));
  o.timeStep_s = 0.1 * std::sqrt(bodies[0].mass_kg / o.contact.normalStiffness_N_m);
  Simulation sim(bodies, o);
  PeriodicCell cell = cube(n * cubic0);
  const double target = 3e5;  // Pa: overlap 0.3 voxel
  cell.stressControlled = {true, true, true};
  cell.targetStress_Pa = Eigen::Vector3d::Constant(target);
  cell.maxStrainRate_1_s = 100.0;
  cell.servoGain = 1.0;
  sim.setPeriodicCell(cell);
  sim.run(4000);
  const Eigen::Matrix3d sigma = sim.contactStress_Pa();
  for (int a = 0; a < 3; ++a) CHECK(sigma(a, a) == Approx(target).epsilon(0.02));
  const double spacing = sim.periodicCell().size_m.x() / n / std::sqrt(2.0);
  const double overlap = d - spacing;
  CHECK(o.contact.normalStiffness_N_m * overlap ==
        Approx(target * spacing * spacing / (2 * std::sqrt(2.0))).epsilon(0.02));
  CHECK(sim.statistics().touchingPairs == bodies.size() * 6);
}

TEST_CASE("a periodic cell shorter than twice the grain reach is a runtime error",
          "[dem][periodic]") {
  // A servo-controlled cell shrinks during a run: a run-time state, which a diagnosis scores as
  // a failed run (an invalid_argument would mean a model it cannot run at all).
  const AvatarPtr s = test::sphereAvatar(46);
  const double d = s->equivalentDiameter_vox() * s->voxelSize_m();
  SimulationOptions o;
  o.narrowPhase.mode = ContactMode::PerPair;
  o.timeStep_s = 1e-8;
  Simulation sim({makeBody(s, Eigen::Vector3d::Constant(0.5 * d)),
                  makeBody(s, Eigen::Vector3d::Constant(1.5 * d))},
                 o);
  sim.setPeriodicCell(cube(1.5 * d));  // under 2 x (2 bounding radii): at least 2 d is needed
  CHECK_THROWS_MATCHES(
      sim.step(), std::runtime_error,
      Catch::Predicate<std::runtime_error>([](const std::runtime_error& e) {
        return std::string(e.what()).find("is shorter than twice the largest grain reach") !=
               std::string::npos;
      }));
}
