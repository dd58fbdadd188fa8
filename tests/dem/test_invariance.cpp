// Invariances: a rigidly moved scene gives the moved result, 1 and 2 threads give bit-identical
// trajectories, and a run resumed from a checkpoint continues exactly; bad checkpoints are refused.
#include "../test_helpers.h"
#include "dem_fixtures.h"

#include <tbb/global_control.h>

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

using namespace avatar;

namespace {

/// Twelve ellipsoids of three shapes falling into a box of four walls and a floor, touching early.
struct BoxScene {
  std::vector<Body> bodies;
  std::vector<Wall> walls;
  SimulationOptions options;
};

BoxScene boxScene(const Eigen::Isometry3d& move = Eigen::Isometry3d::Identity()) {
  AvatarOptions ao;
  ao.material.voxelSize_m = 2e-5;
  const AvatarPtr shapes[3] = {makeEllipsoidAvatar(Eigen::Vector3d(9, 7, 5), ao),
                               makeEllipsoidAvatar(Eigen::Vector3d(8, 8, 6), ao),
                               makeSuperquadricAvatar(Eigen::Vector3d(8, 7, 6), 0.6, 0.8, ao)};
  BoxScene s;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> jitter(-0.2e-4, 0.2e-4);
  const Eigen::Matrix3d R = move.linear();
  for (int n = 0; n < 12; ++n) {
    // Bounding radius 0.18 mm: 0.37 mm apart, the lowest layer almost on the floor.
    const Eigen::Vector3d p(0.37e-3 * (n % 3) + jitter(rng), 0.37e-3 * ((n / 3) % 2) + jitter(rng),
                            0.19e-3 + 0.37e-3 * (n / 6) + jitter(rng));
    const Eigen::Quaterniond q(Eigen::AngleAxisd(0.3 * n, test::randomDirection(rng)));
    Body b = makeBody(shapes[n % 3], move * p, Eigen::Quaterniond(R) * q);
    b.velocity_m_s = R * Eigen::Vector3d(0.05 * (n % 2) - 0.025, 0.02, -0.3 + 0.02 * (n % 5));
    s.bodies.push_back(b);
  }
  ContactParameters wc;
  wc.normalStiffness_N_m = 200;
  wc.shearStiffness_N_m = 150;
  wc.friction = 0.4;
  const std::pair<Eigen::Vector3d, Eigen::Vector3d> planes[] = {{{0, 0, 0}, {0, 0, 1}},
                                                                {{-0.2e-3, 0, 0}, {1, 0, 0}},
                                                                {{0.95e-3, 0, 0}, {-1, 0, 0}},
                                                                {{0, -0.2e-3, 0}, {0, 1, 0}},
                                                                {{0, 0.57e-3, 0}, {0, -1, 0}}};
  for (const auto& pl : planes) s.walls.push_back(planeWall(move * pl.first, R * pl.second, wc));
  s.options.timeStep_s = 2e-7;
  s.options.gravity_m_s2 = R * Eigen::Vector3d(0, 0, -9.81);
  s.options.contact.normalStiffness_N_m = 200;
  s.options.contact.shearStiffness_N_m = 150;
  s.options.contact.friction = 0.4;
  // Viscous: local non-viscous damping acts per world axis, so it is not rotation invariant.
  s.options.damping = {Damping::Kind::Viscous, 50.0};
  return s;
}

Simulation makeSim(const BoxScene& s) {
  Simulation sim(s.bodies, s.options);
  for (const Wall& w : s.walls) sim.addWall(w);
  return sim;
}

bool identical(const std::vector<Body>& a, const std::vector<Body>& b) {
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].position_m != b[i].position_m || a[i].velocity_m_s != b[i].velocity_m_s ||
        a[i].orientation.coeffs() != b[i].orientation.coeffs() ||
        a[i].angularVelocityBody_rad_s != b[i].angularVelocityBody_rad_s)
      return false;
  return true;
}

}  // namespace

TEST_CASE("rotating and translating the whole scene changes nothing", "[dem][invariance]") {
  const Eigen::Isometry3d move = Eigen::Translation3d(0.3, -1.2, 0.7) *
                                 Eigen::AngleAxisd(0.9, Eigen::Vector3d(1, -2, 3).normalized());
  Simulation a = makeSim(boxScene());
  Simulation b = makeSim(boxScene(move));
  std::size_t grainContacts = 0, wallContacts = 0;
  Simulation::RunOptions ro;
  ro.steps = 2500;
  ro.everyStep = [&](const Simulation& s) {
    for (const ContactOutput& c : s.contacts()) (c.b >= 0 ? grainContacts : wallContacts) += 1;
  };
  a.run(ro);
  b.run(2500);
  // The grains do touch the floor, the walls and each other (contact-steps over the run).
  REQUIRE(grainContacts > 100);
  REQUIRE(wallContacts > 100);
  // Tolerance: the moved scene is sampled at other float coordinates (1e-7 relative), which the
  // contacts amplify a little over 2500 steps; 1e-4 of a voxel on positions is far below physics.
  for (std::size_t i = 0; i < a.bodies().size(); ++i) {
    const Body& p = a.bodies()[i];
    const Body& q = b.bodies()[i];
    CHECK((move * p.position_m - q.position_m).norm() < 2e-9);
    CHECK((move.linear() * p.velocity_m_s - q.velocity_m_s).norm() <
          1e-4 * std::max(1e-3, p.velocity_m_s.norm()) + 1e-6);
  }
  for (std::size_t w = 0; w < a.walls().size(); ++w)
    CHECK((move.linear() * a.wallForce_N(w) - b.wallForce_N(w)).norm() <=
          1e-3 * a.wallForce_N(w).norm() + 1e-9);
}

TEST_CASE("1 and 2 threads give bit-identical trajectories", "[dem][invariance]") {
  std::vector<Body> one, two;
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
    Simulation s = makeSim(boxScene());
    s.run(800);
    one = s.bodies();
  }
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
    Simulation s = makeSim(boxScene());
    s.run(800);
    two = s.bodies();
  }
  CHECK(identical(one, two));
}

TEST_CASE("a run resumed from a checkpoint continues exactly", "[dem][invariance]") {
  const std::string dir = test::tempFolder("checkpoint");
  const std::string path = dir + "/run.ckpt";
  Simulation whole = makeSim(boxScene());
  Simulation::RunOptions ro;
  ro.steps = 600;
  ro.checkpointPath = path;
  ro.checkpointEvery = 400;
  whole.run(ro);  // checkpoint at step 400
  Simulation resumed = makeSim(boxScene());
  resumed.loadCheckpoint(path);
  CHECK(resumed.stepCount() == 400);
  resumed.run(200);
  CHECK(resumed.stepCount() == whole.stepCount());
  CHECK(identical(whole.bodies(), resumed.bodies()));
  CHECK(resumed.time_s() == whole.time_s());

  // A truncated checkpoint is refused by name and leaves the simulation as it was.
  const std::string cut = dir + "/cut.ckpt";
  {
    std::ifstream in(path, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  }
  Simulation fresh = makeSim(boxScene());
  CHECK_THROWS_WITH(fresh.loadCheckpoint(cut),
                    Catch::Contains(cut) && Catch::Contains("truncated"));
  CHECK(fresh.stepCount() == 0);
  // A checkpoint of another scene is refused.
  BoxScene other = boxScene();
  other.bodies.pop_back();
  Simulation wrong = makeSim(other);
  CHECK_THROWS_WITH(wrong.loadCheckpoint(path), Catch::Contains("body count differs"));
  // Writing never leaves a temporary file behind.
  std::size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) files += e.is_regular_file();
  CHECK(files == 2);
}
