// Motion against closed forms: head-on impact (energy, restitution), a block sliding to rest, a
// sphere going from sliding to rolling at 5/7 of its speed, a grain resting on a wall, torque-free
// rotation, the time-step guard, and a level-set sphere rolling on without gaining energy.
#include "../test_helpers.h"
#include "dem_fixtures.h"

#include <catch2/catch.hpp>

using namespace avatar;

namespace {

/// Two D = 46 spheres (10 um voxels) approaching head-on along x at relative speed v_rel.
double headOnRestitution(ContactMode mode, double restitution, double* energyRatio) {
  const AvatarPtr s = test::sphereAvatar(46);
  const double d = s->equivalentDiameter_vox() * s->voxelSize_m();
  const double gap = 0.5 * s->voxelSize_m(), vRel = 0.4;
  std::vector<Body> bodies = {makeBody(s, Eigen::Vector3d::Zero()),
                              makeBody(s, Eigen::Vector3d(d + gap, 0, 0))};
  bodies[0].velocity_m_s = Eigen::Vector3d(0.5 * vRel, 0, 0);
  bodies[1].velocity_m_s = Eigen::Vector3d(-0.5 * vRel, 0, 0);
  SimulationOptions o;
  o.contact.normalStiffness_N_m = 1e3;
  o.contact.tangentialLaw = "none";
  o.contact.restitution = restitution;
  o.narrowPhase.mode = mode;
  const double mEff = 0.5 * bodies[0].mass_kg;
  o.timeStep_s =
      M_PI * std::sqrt(mEff / o.contact.normalStiffness_N_m) / 200.0;  // 200 steps per contact
  Simulation sim(bodies, o);
  const double before = sim.kineticEnergy_J();
  sim.run(3000);
  const auto& b = sim.bodies();
  if (energyRatio) *energyRatio = sim.kineticEnergy_J() / before;
  return (b[1].velocity_m_s.x() - b[0].velocity_m_s.x()) / vRel;
}

/// A sphere of `radius_m` settled on a plane wall under `o` (3,000 steps, local damping 0.5), then
/// set rolling without slip at `v0` along x: the undamped simulation that rolls on.
Simulation rollingOnPlane(const AvatarPtr& sphere, double radius_m, const ContactParameters& wall,
                          SimulationOptions o, double v0) {
  o.damping = {Damping::Kind::NonViscous, 0.5};
  Simulation settle({makeBody(sphere, Eigen::Vector3d(0, 0, radius_m))}, o);
  settle.addWall(planeWall(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), wall));
  settle.run(3000);
  std::vector<Body> bodies = settle.bodies();
  bodies[0].velocity_m_s = Eigen::Vector3d(v0, 0, 0);
  bodies[0].setAngularVelocity(Eigen::Vector3d(0, v0 / radius_m, 0));
  o.damping = Damping();
  Simulation roll(bodies, o);
  roll.addWall(settle.walls()[0]);
  return roll;
}

}  // namespace

TEST_CASE("head-on impact without damping conserves kinetic energy within 0.5 %",
          "[dem][dynamics]") {
  double ratio = 0.0;
  CHECK(headOnRestitution(ContactMode::PerPair, 1.0, &ratio) == Approx(1.0).margin(0.005));
  CHECK(ratio == Approx(1.0).margin(0.005));
  // Per node the total energy is kept too, but the discrete nodes make the force slightly
  // off-centre: a few % of it goes into spin, so only the energy is checked.
  headOnRestitution(ContactMode::PerNode, 1.0, &ratio);
  CHECK(ratio == Approx(1.0).margin(0.005));
}

TEST_CASE("head-on impact with contact damping gives the restitution coefficient",
          "[dem][dynamics]") {
  // Linear spring-dashpot: the restitution is exact for the pair law; 2 % covers the time
  // discretisation (200 steps per contact) and the no-attraction cut at the end of the contact.
  for (double e : {0.9, 0.5})
    CHECK(headOnRestitution(ContactMode::PerPair, e, nullptr) == Approx(e).epsilon(0.02));
}

TEST_CASE("a block sliding on a plane stops where Coulomb friction says", "[dem][dynamics]") {
  AvatarOptions ao;
  ao.material.voxelSize_m = 1e-4;
  // A brick with distinct axes, so that its principal frame is its own (a cube's is arbitrary).
  const AvatarPtr cube = makeSuperquadricAvatar(Eigen::Vector3d(14, 11, 8), 0.2, 0.2, ao);
  const double g = 9.81, mu = 0.4, v0 = 0.05;
  ContactParameters wallContact;
  wallContact.normalStiffness_N_m = 10.0;
  wallContact.shearStiffness_N_m = 10.0;
  wallContact.friction = mu;
  // The cube's lowest face is at -half-size along z of the avatar frame (its axes are the cube's).
  double zMin = 0.0;
  for (std::size_t n = 0; n < cube->nodeCount(); ++n)
    zMin = std::min(zMin, double(cube->node(n).z()));
  Body b = makeBody(cube, Eigen::Vector3d(0, 0, -zMin * 1e-4));
  SimulationOptions o;
  o.gravity_m_s2 = Eigen::Vector3d(0, 0, -g);
  o.timeStep_s = 1e-5;
  o.damping = {Damping::Kind::NonViscous, 0.3};
  Simulation sim({b}, o);
  sim.addWall(planeWall(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), wallContact));
  sim.run(3000);  // settle on the floor
  REQUIRE(sim.bodies()[0].velocity_m_s.norm() < 1e-4);
  sim.bodies()[0].velocity_m_s = Eigen::Vector3d(v0, 0, 0);
  SimulationOptions free = o;
  free.damping = Damping();
  Simulation slide(sim.bodies(), free);
  slide.addWall(sim.walls()[0]);
  const double x0 = slide.bodies()[0].position_m.x();
  slide.run(3000);  // v0 / (mu g) = 12.7 ms: stopped well before 30 ms
  const double distance = slide.bodies()[0].position_m.x() - x0;
  // Stopped: what is left is the undamped ringing of the shear springs (amplitude ~1e-7 m).
  CHECK(std::abs(slide.bodies()[0].velocity_m_s.x()) < 0.05 * v0);
  // v0^2 / (2 mu g); 2 % allows the shear springs' elastic slip and the per-step sampling.
  CHECK(distance == Approx(v0 * v0 / (2 * mu * g)).epsilon(0.02));
}

TEST_CASE("a sphere sliding without spin rolls off at 5/7 of its initial speed",
          "[dem][dynamics]") {
  const AvatarPtr s = test::sphereAvatar(46, 1e-4, 1.5f);
  const double radius = 0.5 * s->equivalentDiameter_vox() * 1e-4, g = 9.81, v0 = 0.1;
  ContactParameters wallContact;
  wallContact.normalStiffness_N_m = 1.0;
  wallContact.shearStiffness_N_m = 1.0;
  wallContact.friction = 0.3;
  SimulationOptions o;
  o.gravity_m_s2 = Eigen::Vector3d(0, 0, -g);
  o.timeStep_s = 5e-5;
  o.damping = {Damping::Kind::NonViscous, 0.3};
  Simulation settle({makeBody(s, Eigen::Vector3d(0, 0, radius))}, o);
  settle.addWall(planeWall(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), wallContact));
  settle.run(4000);
  std::vector<Body> bodies = settle.bodies();
  bodies[0].velocity_m_s = Eigen::Vector3d(v0, 0, 0);
  bodies[0].angularVelocityBody_rad_s.setZero();
  SimulationOptions free = o;
  free.damping = Damping();
  Simulation roll(bodies, free);
  roll.addWall(settle.walls()[0]);
  roll.run(600);  // sliding ends at 2 v0 / (7 mu g) = 9.7 ms; then roll on
  // Averaged over 20 ms of rolling: the contact patch moves over discrete nodes, so speed and
  // spin ripple a little about their means.
  double v = 0.0, spin = 0.0;
  const int samples = 400;
  for (int n = 0; n < samples; ++n) {
    roll.step();
    v += roll.bodies()[0].velocity_m_s.x() / samples;
    spin += roll.bodies()[0].angularVelocity_rad_s().y() * radius / samples;
  }
  CHECK(v == Approx(5.0 / 7.0 * v0).epsilon(0.02));
  CHECK(spin == Approx(v).epsilon(0.02));
}

TEST_CASE("a grain resting on a wall carries m g", "[dem][dynamics]") {
  AvatarOptions ao;
  ao.material.voxelSize_m = 1e-4;
  const AvatarPtr e = makeEllipsoidAvatar(Eigen::Vector3d(14, 10, 7), ao);
  const double g = 9.81;
  ContactParameters wallContact;
  wallContact.normalStiffness_N_m = 5.0;
  SimulationOptions o;
  o.gravity_m_s2 = Eigen::Vector3d(0, 0, -g);
  o.timeStep_s = 2e-5;
  o.damping = {Damping::Kind::NonViscous, 0.5};
  for (ContactMode mode : {ContactMode::PerNode, ContactMode::PerPair}) {
    o.narrowPhase.mode = mode;
    const Eigen::Quaterniond q(Eigen::AngleAxisd(0.5, Eigen::Vector3d(1, 2, 0).normalized()));
    Simulation sim({makeBody(e, Eigen::Vector3d(0, 0, 1.6e-3), q)}, o);
    const std::size_t floor =
        sim.addWall(planeWall(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), wallContact));
    sim.run(40000);
    const double mg = sim.bodies()[0].mass_kg * g;
    INFO("mode " << int(mode));
    CHECK(sim.wallForce_N(floor).z() == Approx(-mg).epsilon(0.005));
    // At rest: kinetic energy below 1e-6 of m g times the grain size (local damping leaves a
    // residual ripple of order 1e-7).
    INFO("kinetic energy " << sim.kineticEnergy_J() << " J");
    CHECK(sim.kineticEnergy_J() < 1e-6 * mg * 2.8e-3);
  }
}

TEST_CASE("torque-free rotation of an asymmetric grain conserves energy and angular momentum",
          "[dem][dynamics]") {
  AvatarOptions ao;
  ao.material.voxelSize_m = 1e-4;
  const AvatarPtr e = makeEllipsoidAvatar(Eigen::Vector3d(14, 10, 7), ao);
  Body b = makeBody(e, Eigen::Vector3d::Zero());
  b.angularVelocityBody_rad_s = Eigen::Vector3d(3.0, 0.2, 4.0);  // near the stable axes, tumbling
  SimulationOptions o;
  o.timeStep_s = 1e-4;
  Simulation sim({b}, o);
  auto momentum = [](const Body& x) {
    return Eigen::Vector3d(x.orientation *
                           x.inertia_kgm2.cwiseProduct(x.angularVelocityBody_rad_s));
  };
  const double e0 = sim.bodies()[0].kineticEnergy_J();
  const Eigen::Vector3d l0 = momentum(sim.bodies()[0]);
  sim.run(20000);  // 2 s, about 10 turns
  CHECK(sim.bodies()[0].kineticEnergy_J() == Approx(e0).epsilon(0.005));
  CHECK((momentum(sim.bodies()[0]) - l0).norm() < 0.005 * l0.norm());
}

TEST_CASE(
    "an elongated grain striking a wall tip first at the critical step estimate keeps its energy",
    "[dem][dynamics]") {
  // The estimate's rotational bound uses the turning radius (about half the bounding radius of
  // this 20 x 8 x 8 voxel ellipsoid): the step is the longest an elongated grain is given, so
  // an undamped, spinning, oblique impact per node must neither gain energy (an unstable step
  // gains it) nor, frictionless, lose it.
  AvatarOptions ao;
  ao.material.voxelSize_m = 1e-4;
  const AvatarPtr prolate = makeEllipsoidAvatar(Eigen::Vector3d(20, 8, 8), ao);
  for (const char* law : {"none", "coulomb"}) {
    ContactParameters wall;
    wall.normalStiffness_N_m = 100.0;
    wall.shearStiffness_N_m = 70.0;
    wall.friction = 0.5;
    wall.tangentialLaw = law;
    Body b = makeBody(prolate, Eigen::Vector3d(0, 0, 2.2e-3),
                      Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitY())));
    b.velocity_m_s = Eigen::Vector3d(0.01, 0, -0.05);
    b.setAngularVelocity(Eigen::Vector3d(3.0, 20.0, -5.0));
    SimulationOptions o;
    o.narrowPhase.mode = ContactMode::PerNode;
    Simulation sim({b}, o);
    sim.addWall(planeWall(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), wall));
    sim.setTimeStep(sim.criticalTimeStep_s());  // with the wall's springs
    const double before = sim.kineticEnergy_J();
    bool touched = false;
    std::size_t freeSteps = 0;
    for (int n = 0; n < 20000 && freeSteps < 200; ++n) {
      sim.step();
      const bool touching = sim.wallNormalForce_N(0) > 0.0;
      touched = touched || touching;
      freeSteps = touched && !touching ? freeSteps + 1 : 0;
    }
    INFO(law << ": " << sim.kineticEnergy_J() / before << " of the energy, step "
             << sim.options().timeStep_s << " s");
    REQUIRE(touched);
    REQUIRE(freeSteps == 200);  // it struck and flew off
    CHECK(sim.bodies()[0].velocity_m_s.z() > 0.0);
    if (std::string(law) == "none")
      CHECK(sim.kineticEnergy_J() == Approx(before).epsilon(0.01));
    else
      CHECK(sim.kineticEnergy_J() < 1.005 * before);
  }
}

TEST_CASE("a time step above the critical estimate is refused with the limit", "[dem][dynamics]") {
  const AvatarPtr s = test::sphereAvatar(23);
  SimulationOptions o;
  o.contact.normalStiffness_N_m = 1e5;
  const std::vector<Body> pair = {makeBody(s, Eigen::Vector3d::Zero()),
                                  makeBody(s, Eigen::Vector3d(1e-3, 0, 0))};
  Simulation probe(pair, o);
  const double limit = probe.criticalTimeStep_s();
  REQUIRE(limit > 0.0);
  o.timeStep_s = 2.0 * limit;
  Simulation sim(pair, o);
  CHECK_THROWS_WITH(sim.step(), Catch::Contains("exceeds the critical estimate") &&
                                    Catch::Contains("use a step <="));
  o.allowUnstableTimeStep = true;
  Simulation forced(pair, o);
  CHECK_NOTHROW(forced.step());
  o.timeStep_s = -1.0;
  CHECK_THROWS_WITH(Simulation({makeBody(s, Eigen::Vector3d::Zero())}, o),
                    Catch::Contains("time step must be positive"));
}

TEST_CASE("rolling resistance decelerates a rolling sphere at 5/7 mu_r g", "[dem][dynamics]") {
  // Constant-moment rolling resistance M = mu_r R* F_n (R* = R against a plane): a sphere rolling
  // without slip decelerates at a = (5/7) mu_r g, so it stops after v0^2 / (2 a).
  const AvatarPtr s = test::sphereAvatar(46, 1e-4);
  const double radius = 0.5 * s->equivalentDiameter_vox() * 1e-4, g = 9.81, v0 = 0.05, muR = 0.05;
  ContactParameters wallContact;
  wallContact.normalStiffness_N_m = 20.0;
  wallContact.shearStiffness_N_m = 20.0;
  wallContact.friction = 0.5;
  wallContact.rollingFriction = muR;
  SimulationOptions o;
  o.gravity_m_s2 = Eigen::Vector3d(0, 0, -g);
  o.timeStep_s = 5e-5;
  o.narrowPhase.mode = ContactMode::PerPair;
  Simulation roll = rollingOnPlane(s, radius, wallContact, o, v0);
  const double x0 = roll.bodies()[0].position_m.x();
  double stopped = 0.0;
  for (int n = 0; n < 4000 && stopped == 0.0; ++n) {
    roll.step();
    if (roll.bodies()[0].velocity_m_s.x() <= 0.0) stopped = roll.bodies()[0].position_m.x() - x0;
  }
  // 3 %: the stop is read to one step, and the contact's shear spring takes a little slack.
  CHECK(stopped == Approx(v0 * v0 / (2.0 * 5.0 / 7.0 * muR * g)).epsilon(0.03));
}

TEST_CASE("a level-set sphere rolling on a plane gains under 10 % kinetic energy in 17 radii",
          "[dem][dynamics]") {
  // No rolling resistance, no damping: the exact sphere rolls on at its speed. The level set's
  // facets ripple the contact point; a search for the deepest point that stops short of it holds
  // the point behind the roll, and the normal force's moment then drives the roll (before the
  // finer search: +24 % here).
  AvatarOptions ao;
  ao.material.voxelSize_m = 1e-4;
  const AvatarPtr s = makeSphereAvatar(12.0, ao);
  const double radius = 0.5 * s->equivalentDiameter_vox() * 1e-4, v0 = 0.05;
  ContactParameters wallContact;
  wallContact.normalStiffness_N_m = 20.0 * 12.0 / 46.0;
  wallContact.shearStiffness_N_m = wallContact.normalStiffness_N_m;
  wallContact.friction = 0.5;
  SimulationOptions o;
  o.gravity_m_s2 = Eigen::Vector3d(0, 0, -9.81);
  o.timeStep_s = 5e-5 * 12.0 / 46.0;
  o.narrowPhase.mode = ContactMode::PerPair;
  o.narrowPhase.analyticSpheres = false;  // through the level set
  Simulation roll = rollingOnPlane(s, radius, wallContact, o, v0);
  const double before = roll.kineticEnergy_J(), x0 = roll.bodies()[0].position_m.x();
  roll.run(16000);
  CHECK((roll.bodies()[0].position_m.x() - x0) / radius == Approx(17.4).epsilon(0.05));
  CHECK(roll.kineticEnergy_J() / before == Approx(1.0).margin(0.10));
}

TEST_CASE("grain rotation angles since a start, the walls' bodies left out", "[dem]") {
  std::vector<Body> bodies(3);
  bodies[1].group = 1;  // a membrane sphere: not a grain
  const std::vector<Eigen::Quaterniond> start = grainOrientations(bodies);
  REQUIRE(start.size() == 2);
  bodies[0].orientation =
      Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()));
  bodies[1].orientation = Eigen::Quaterniond(Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitX()));
  bodies[2].orientation = Eigen::Quaterniond(Eigen::AngleAxisd(-2.5, Eigen::Vector3d::UnitZ()));
  const std::vector<double> angle = grainRotationAngles_rad(start, bodies);
  REQUIRE(angle.size() == 2);
  CHECK(angle[0] == Approx(0.3).epsilon(1e-12));
  CHECK(angle[1] == Approx(2.5).epsilon(1e-12));
  // From a rotated start: the rotation between the two orientations, not from the identity.
  const std::vector<double> since = grainRotationAngles_rad(grainOrientations(bodies), bodies);
  CHECK(since[0] == Approx(0.0).margin(1e-12));
  CHECK_THROWS(grainRotationAngles_rad({start[0]}, bodies));
}
