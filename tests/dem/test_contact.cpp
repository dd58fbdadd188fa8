// Contact between two level-set spheres against closed forms: linear and Hertz laws per pair,
// the per-node sum against the exact node depths, and moments about the centroids.
#include "../test_helpers.h"
#include "dem_fixtures.h"

#include "avatar/dem/box_deposition.h"
#include "avatar/vdb/shape/sand_grains.h"

#include <algorithm>
#include <random>

#include <catch2/catch.hpp>

using namespace avatar;

TEST_CASE("two LS spheres pressed together: per-pair linear force = k_n overlap within 1 %",
          "[dem][contact]") {
  // Through the level sets (the path of any grain shape), with closed-form spheres off.
  const AvatarPtr s = test::sphereAvatar(46);
  const double d = s->equivalentDiameter_vox() * s->voxelSize_m();
  ContactParameters p;
  p.normalStiffness_N_m = 1e3;
  std::mt19937 rng(3);
  for (double overlapVox : {0.2, 0.4, 0.6}) {
    const Eigen::Vector3d dir = test::randomDirection(rng);
    const Eigen::Quaterniond qa(Eigen::AngleAxisd(1.1, test::randomDirection(rng)));
    const Eigen::Quaterniond qb(Eigen::AngleAxisd(2.3, test::randomDirection(rng)));
    const double overlap = overlapVox * s->voxelSize_m();
    const Body a = makeBody(s, Eigen::Vector3d::Zero(), qa);
    const Body b = makeBody(s, dir * (d - overlap), qb);
    const PairResult r = test::contactOf(a, b, p, ContactMode::PerPair, nullptr, false);
    // Exact: along -dir (A pushed away from B), size k_n * overlap. 1 %: the level set's phi
    // error is about 0.005 voxel on a D = 46 sphere, under 1 % of the smallest overlap.
    CHECK(r.forceA_N.norm() == Approx(p.normalStiffness_N_m * overlap).epsilon(0.01));
    CHECK(test::angleDeg(r.forceA_N, -dir) < 0.5);
    // Central force: no moment about either centroid (lever parallel to the force), up to the
    // 1/20-voxel lateral tolerance of the deepest-point search: 5e-3 F d.
    CHECK(r.torqueA_Nm.norm() < 5e-3 * r.forceA_N.norm() * d);
    CHECK(r.torqueB_Nm.norm() < 5e-3 * r.forceA_N.norm() * d);
  }
}

TEST_CASE("sphere pairs in closed form: k_n overlap exactly, and the level sets' answer within 1 %",
          "[dem][contact]") {
  const AvatarPtr s = test::sphereAvatar(46);
  REQUIRE(s->isSphere());
  const double r = s->sphereRadius_vox() * s->voxelSize_m();
  ContactParameters p;
  p.normalStiffness_N_m = 1e3;
  p.friction = 0.5;
  std::mt19937 rng(4);
  for (double overlapVox : {0.2, 0.4, 0.6}) {
    const Eigen::Vector3d dir = test::randomDirection(rng);
    const Eigen::Quaterniond qa(Eigen::AngleAxisd(0.7, test::randomDirection(rng)));
    const double overlap = overlapVox * s->voxelSize_m();
    Body a = makeBody(s, Eigen::Vector3d::Zero(), qa);
    const Body b = makeBody(s, dir * (2 * r - overlap));
    std::vector<ContactRecord> records;
    const PairResult exact = test::contactOf(a, b, p, ContactMode::PerPair, &records);
    CHECK(exact.forceA_N.norm() == Approx(p.normalStiffness_N_m * overlap).epsilon(1e-9));
    CHECK(test::angleDeg(exact.forceA_N, -dir) < 1e-6);
    CHECK(exact.torqueA_Nm.norm() < 1e-12 * exact.forceA_N.norm() * r);
    REQUIRE(records.size() == 1);
    // The point is midway through the overlap, on the line of centres.
    CHECK((records[0].point_m - dir * (r - 0.5 * overlap)).norm() < 1e-12);
    // An independent computation: the deepest-point search on the two level sets.
    const PairResult sampled = test::contactOf(a, b, p, ContactMode::PerPair, nullptr, false);
    CHECK(sampled.forceA_N.norm() == Approx(exact.forceA_N.norm()).epsilon(0.01));
    CHECK(test::angleDeg(sampled.forceA_N, exact.forceA_N) < 0.5);
    // Sliding: the shear force opposes the slip and its moment is about A's centroid with the
    // lever to the contact point (k_s slip, below the Coulomb limit).
    a.velocity_m_s = dir.unitOrthogonal() * 1e-3;
    ContactModel model(p);
    NarrowPhaseOptions o;
    o.mode = ContactMode::PerPair;
    PairResult sliding;
    collide(grainSide(a), grainSide(b), model, o, 1e-6, records, sliding);
    const Eigen::Vector3d shear = sliding.forceA_N - sliding.forceA_N.dot(dir) * dir;
    CHECK(shear.norm() == Approx(p.shearStiffness_N_m * 1e-9).epsilon(1e-6));
    CHECK(test::angleDeg(shear, -a.velocity_m_s) < 1e-6);
    CHECK((sliding.torqueA_Nm - (dir * (r - 0.5 * overlap)).cross(sliding.forceA_N)).norm() <
          1e-12 * sliding.forceA_N.norm() * r);
  }
  // Apart: no force, and the clearance is the gap between the two surfaces.
  const Body a = makeBody(s, Eigen::Vector3d::Zero());
  const Body b = makeBody(s, Eigen::Vector3d(0, 0, 2 * r + 3e-6));
  const PairResult apart = test::contactOf(a, b, p, ContactMode::PerPair);
  CHECK(apart.forceA_N.norm() == 0.0);
  CHECK(apart.clearance_m == Approx(3e-6).epsilon(1e-9));
}

TEST_CASE("two LS spheres pressed together: Hertz force from the level-set curvature within 1 %",
          "[dem][contact]") {
  const AvatarPtr s = test::sphereAvatar(46);
  const double radius = 0.5 * s->equivalentDiameter_vox() * s->voxelSize_m();
  ContactParameters p;
  p.normalLaw = "hertz";
  p.youngModulus_Pa = 1e8;
  p.poissonRatio = 0.3;
  const double eStar = p.youngModulus_Pa / (2.0 * (1.0 - p.poissonRatio * p.poissonRatio));
  for (double overlapVox : {0.3, 0.6}) {
    const double overlap = overlapVox * s->voxelSize_m();
    const Body a = makeBody(s, Eigen::Vector3d::Zero());
    const Body b = makeBody(s, Eigen::Vector3d(1, 2, 2).normalized() * (2 * radius - overlap));
    const PairResult r = test::contactOf(a, b, p, ContactMode::PerPair, nullptr, false);
    const double hertz = 4.0 / 3.0 * eStar * std::sqrt(radius / 2.0) * std::pow(overlap, 1.5);
    CHECK(r.forceA_N.norm() == Approx(hertz).epsilon(0.01));
  }
  // In closed form the radii are the spheres' own: Hertz to rounding.
  const double exactRadius = s->sphereRadius_vox() * s->voxelSize_m();
  const double overlap = 0.4 * s->voxelSize_m();
  const Body a = makeBody(s, Eigen::Vector3d::Zero());
  const Body b = makeBody(s, Eigen::Vector3d(2, 1, 2).normalized() * (2 * exactRadius - overlap));
  const PairResult r = test::contactOf(a, b, p, ContactMode::PerPair);
  CHECK(r.forceA_N.norm() ==
        Approx(4.0 / 3.0 * eStar * std::sqrt(exactRadius / 2.0) * std::pow(overlap, 1.5))
            .epsilon(1e-9));
}

TEST_CASE("per-node contact: force = k_n x the sum of the exact node depths within 1 %",
          "[dem][contact]") {
  const AvatarPtr s = test::sphereAvatar(46, 1e-5, 1.5f);  // dense nodes: a dozen in the contact
  const double radius = 0.5 * s->equivalentDiameter_vox() * s->voxelSize_m();
  ContactParameters p;
  p.normalStiffness_N_m = 1e3;
  const Eigen::Vector3d dir = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
  const double overlap = 0.6 * s->voxelSize_m();
  const Body a = makeBody(s, Eigen::Vector3d::Zero());
  const Body b = makeBody(s, dir * (2 * radius - overlap),
                          Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitY())));
  std::vector<ContactRecord> records;
  const PairResult r = test::contactOf(a, b, p, ContactMode::PerNode, &records);
  // Independent computation: every node of each sphere, exactly placed, against the exact sphere.
  Eigen::Vector3d expected = Eigen::Vector3d::Zero();
  std::size_t expectedNodes = 0;
  const Body* sides[2] = {&a, &b};
  for (int side = 0; side < 2; ++side) {
    const Body& m = *sides[side];
    const Body& o = *sides[1 - side];
    for (std::size_t n = 0; n < s->nodeCount(); ++n) {
      const Eigen::Vector3d node =
          m.position_m + m.orientation * (s->node(n).cast<double>() * s->voxelSize_m());
      const Eigen::Vector3d fromO = node - o.position_m;
      const double depth = radius - fromO.norm();
      if (depth <= 0) continue;
      ++expectedNodes;
      const Eigen::Vector3d pushA =
          side == 0 ? Eigen::Vector3d(fromO.normalized()) : Eigen::Vector3d(-fromO.normalized());
      expected += p.normalStiffness_N_m * depth * pushA;
    }
  }
  REQUIRE(expectedNodes >= 8);
  // Nodes within 0.01 voxel of the surface may fall either side: allow one node of difference.
  CHECK(std::abs(double(records.size()) - double(expectedNodes)) <= 1.0);
  CHECK((r.forceA_N - expected).norm() < 0.01 * expected.norm());
}

TEST_CASE("LS sphere pressed on an analytic plane wall: force = k_n overlap within 1 %",
          "[dem][contact]") {
  // The per-pair deepest point is refined between nodes to the sphere's pole.
  const AvatarPtr s = test::sphereAvatar(46);
  const double radius = 0.5 * s->equivalentDiameter_vox() * s->voxelSize_m();
  ContactParameters p;
  p.normalStiffness_N_m = 2e3;
  const Wall floor = planeWall(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), p);
  ContactModel model(p);
  NarrowPhaseOptions o;
  o.mode = ContactMode::PerPair;
  const double exactRadius = s->sphereRadius_vox() * s->voxelSize_m();
  for (bool closedForm : {false, true}) {
    o.analyticSpheres = closedForm;
    for (double overlapVox : {0.25, 0.5}) {
      const double overlap = overlapVox * s->voxelSize_m();
      const Body ball = makeBody(
          s, Eigen::Vector3d(0, 0, (closedForm ? exactRadius : radius) - overlap),
          Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 1, 0).normalized())));
      std::vector<ContactRecord> rec;
      PairResult r;
      collide(grainSide(ball), wallSide(floor), model, o, 1e-9, rec, r);
      // Closed form: to rounding; through the level set: within its phi error.
      CHECK(r.forceA_N.z() ==
            Approx(p.normalStiffness_N_m * overlap).epsilon(closedForm ? 1e-9 : 0.01));
      CHECK(std::hypot(r.forceA_N.x(), r.forceA_N.y()) < 1e-3 * r.forceA_N.z());
    }
  }
}

TEST_CASE("contact laws are found by name and bad parameters are refused", "[dem][contact]") {
  ContactParameters p;
  p.normalLaw = "plastic";
  CHECK_THROWS_WITH(ContactModel(p),
                    Catch::Contains("unknown normal law 'plastic'") && Catch::Contains("hertz"));
  p = ContactParameters();
  p.friction = -0.1;
  CHECK_THROWS_WITH(ContactModel(p), Catch::Contains("friction"));
  p = ContactParameters();
  p.restitution = 0.0;
  CHECK_THROWS_WITH(ContactModel(p), Catch::Contains("restitution"));
  CHECK(normalLawNames() == std::vector<std::string>{"hertz", "linear"});
}

TEST_CASE("local radius of curvature from the level set: a sphere's radius within 2 %",
          "[dem][contact]") {
  // Hertz and rolling resistance read it; points on and just inside the surface, any direction.
  const AvatarPtr s = test::sphereAvatar(46);
  const double radius = 0.5 * s->equivalentDiameter_vox() * s->voxelSize_m();
  const Body b = makeBody(s, Eigen::Vector3d(1e-3, 2e-3, 3e-3),
                          Eigen::Quaterniond(Eigen::AngleAxisd(0.8, Eigen::Vector3d::UnitX())));
  const ContactSide side = grainSide(b);
  SparseSdf::Accessor acc(s->field());
  std::mt19937 rng(5);
  for (int n = 0; n < 50; ++n) {
    const double depth = (n % 3) * 0.3 * s->voxelSize_m();
    const Eigen::Vector3d p = b.position_m + (radius - depth) * test::randomDirection(rng);
    CHECK(curvatureRadius_m(side, acc, p) == Approx(radius - depth).epsilon(0.02));
  }
}

TEST_CASE("LS sphere against the inside of a cylinder wall: k_n overlap along the radius",
          "[dem][contact]") {
  const AvatarPtr s = test::sphereAvatar(46);
  const double radius = 0.5 * s->equivalentDiameter_vox() * s->voxelSize_m();
  ContactParameters p;
  p.normalStiffness_N_m = 2e3;
  const double cell = 10 * radius;  // cylinder radius
  const Eigen::Vector3d axis = Eigen::Vector3d(1, 1, 3).normalized();
  const Wall wall = cylinderWall(Eigen::Vector3d(1e-3, 0, 0), axis, cell, p);
  ContactModel model(p);
  NarrowPhaseOptions o;
  o.mode = ContactMode::PerPair;
  const Eigen::Vector3d out = axis.unitOrthogonal();
  const double overlap = 0.5 * s->voxelSize_m();
  const Body ball = makeBody(s, wall.point_m + 2e-3 * axis + (cell - radius + overlap) * out);
  o.analyticSpheres = false;  // through the level set
  std::vector<ContactRecord> rec;
  PairResult r;
  collide(grainSide(ball), wallSide(wall), model, o, 1e-9, rec, r);
  // The concave wall touches the sphere a little off its pole; its depth is still the overlap.
  CHECK(r.forceA_N.norm() == Approx(p.normalStiffness_N_m * overlap).epsilon(0.01));
  CHECK(test::angleDeg(r.forceA_N, -out) < 0.5);
  CHECK(r.normalForce_N == Approx(r.forceA_N.norm()).epsilon(1e-9));  // frictionless here
  // In closed form: the depth from the centre along the radius, to rounding.
  const double exactRadius = s->sphereRadius_vox() * s->voxelSize_m();
  const Body exactBall =
      makeBody(s, wall.point_m + 2e-3 * axis + (cell - exactRadius + overlap) * out);
  o.analyticSpheres = true;
  std::vector<ContactRecord> exactRec;
  PairResult exact;
  collide(grainSide(exactBall), wallSide(wall), model, o, 1e-9, exactRec, exact);
  CHECK(exact.forceA_N.norm() == Approx(p.normalStiffness_N_m * overlap).epsilon(1e-9));
  CHECK(test::angleDeg(exact.forceA_N, -out) < 1e-6);

  // In a simulation, the cylinder's recorded normal force is that magnitude, while its force
  // vector is the opposite of the ball's.
  SimulationOptions so;
  so.timeStep_s = 1e-9;
  so.narrowPhase.mode = ContactMode::PerPair;
  Simulation sim({ball}, so);
  const std::size_t w = sim.addWall(wall);
  sim.step();
  CHECK(sim.wallNormalForce_N(w) == Approx(p.normalStiffness_N_m * overlap).epsilon(0.01));
  CHECK((sim.wallForce_N(w) + sim.force_N(0)).norm() < 1e-12);
}

TEST_CASE("a grain against a sphere: the sphere in closed form agrees with both level sets",
          "[dem][contact]") {
  // An ellipsoid's tip (semi-axis 20 voxels along x) pressed into a sphere on the axis: the tip
  // is the ellipsoid's point nearest the sphere's centre, so the overlap is exact.
  AvatarOptions ao;
  ao.material.voxelSize_m = 1e-5;
  const AvatarPtr grain = makeEllipsoidAvatar(Eigen::Vector3d(20, 14, 10), ao);
  const AvatarPtr sphere = test::sphereAvatar(30);
  const double voxel = 1e-5, r = sphere->sphereRadius_vox() * voxel;
  // The mesh avatar's tip lies where its level set crosses zero on the axis (the mesh is not
  // the exact ellipsoid): found by bisection along x.
  double lo = 15, hi = 25;
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    (grain->sampleFrame(float(mid), 0.f, 0.f).phi < 0.f ? lo : hi) = mid;
  }
  const double tip = 0.5 * (lo + hi) * voxel;
  for (const std::string law : {"linear", "hertz"}) {
    ContactParameters p;
    p.normalLaw = law;
    p.normalStiffness_N_m = 1e3;
    p.youngModulus_Pa = 1e8;
    for (double overlapVox : {0.3, 0.6}) {
      const double overlap = overlapVox * voxel;
      const Body g = makeBody(grain, Eigen::Vector3d::Zero());
      const Body s = makeBody(sphere, Eigen::Vector3d(tip + r - overlap, 0, 0));
      for (bool sphereFirst : {false, true}) {
        const Body& a = sphereFirst ? s : g;
        const Body& b = sphereFirst ? g : s;
        const PairResult mixed = test::contactOf(a, b, p, ContactMode::PerPair);
        const PairResult sampled = test::contactOf(a, b, p, ContactMode::PerPair, nullptr, false);
        // The two paths agree within the sphere's level-set error (phi ~0.005 voxel: 1 %, and
        // the curvature's 2 % for Hertz); the direction is along the axis.
        CHECK(mixed.forceA_N.norm() ==
              Approx(sampled.forceA_N.norm()).epsilon(law == "linear" ? 0.01 : 0.02));
        const Eigen::Vector3d push(sphereFirst ? 1.0 : -1.0, 0.0, 0.0);
        CHECK(test::angleDeg(mixed.forceA_N, push) < 0.5);
        if (law == "linear") {
          // And the exact overlap: the grain's deepest point is its tip.
          CHECK(mixed.forceA_N.norm() == Approx(p.normalStiffness_N_m * overlap).epsilon(0.01));
        }
      }
    }
  }
}

namespace {

/// phi (voxels of `surface`) at node n of `master`, sampled directly: the reference for culling.
float nodePhi_vox(const Body& master, std::size_t n, const Body& surface) {
  const Avatar& m = *master.avatar;
  const Avatar& s = *surface.avatar;
  const Eigen::Vector3d world =
      master.position_m + master.orientation * (m.node(n).cast<double>() * m.voxelSize_m());
  const Eigen::Vector3d frame =
      surface.orientation.conjugate() * (world - surface.position_m) / s.voxelSize_m();
  return s.sampleFrame(float(frame.x()), float(frame.y()), float(frame.z())).phi;
}

/// The nodes of each side that the other's level set reads inside (phi < limit), as record keys.
std::vector<uint32_t> nodesInside(const Body& a, const Body& b, float limit_vox) {
  std::vector<uint32_t> keys;
  const Body* sides[2] = {&a, &b};
  for (int side = 0; side < 2; ++side)
    for (std::size_t n = 0; n < sides[side]->avatar->nodeCount(); ++n)
      if (nodePhi_vox(*sides[side], n, *sides[1 - side]) < limit_vox)
        keys.push_back(uint32_t(n) | (side ? ContactRecord::kSideBit : 0u));
  std::sort(keys.begin(), keys.end());
  return keys;
}

}  // namespace

// The culls of the node loop (sphere, box, cluster, whole grain) must skip no node the level set
// reads inside: an independent computation samples every node of both grains. The poses are the
// hard case: elongated rough grains meeting tip first, 0-0.3 voxel past first touch, where the
// interpolated surface reaches up to ~0.5 voxel beyond the nodes' box. Tolerance: nodes within
// 1e-3 voxel of the surface may fall either side (the loop transforms in float).
TEST_CASE("per node, contact culling skips no node the other level set reads inside",
          "[dem][contact]") {
  SandGrainModel model;
  model.roughness = 0.15;
  model.ratios = {{0.6, 0.55}};
  const std::vector<AvatarPtr> grains = {makeSandGrain(model, 8.0, 1), makeSandGrain(model, 8.0, 2),
                                         makeIrregularGrain(8.0, 3)};
  ContactParameters p;
  p.normalStiffness_N_m = 1e3;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int poses = 0, touching = 0, missed = 0, spurious = 0;
  for (int k = 0; k < 240; ++k) {
    const AvatarPtr& ga = grains[k % grains.size()];
    const AvatarPtr& gb = grains[(k / grains.size()) % grains.size()];
    const double vox = ga->voxelSize_m();
    const Eigen::Quaterniond qa(Eigen::AngleAxisd(M_PI * unit(rng), test::randomDirection(rng)));
    const Eigen::Quaterniond qb(Eigen::AngleAxisd(M_PI * unit(rng), test::randomDirection(rng)));
    // Along A's long axis (its least moment's, x) half of the time, tilted up to ~17 degrees.
    Eigen::Vector3d dir =
        k % 2 ? test::randomDirection(rng)
              : Eigen::Vector3d(qa * Eigen::Vector3d::UnitX() + 0.3 * test::randomDirection(rng));
    dir.normalize();
    auto bodiesAt = [&](double distance_vox) {
      return std::make_pair(makeBody(ga, Eigen::Vector3d::Zero(), qa),
                            makeBody(gb, dir * (distance_vox * vox), qb));
    };
    // First touch by bisection on the direct count, then 0-0.3 voxel closer.
    double apart = ga->boundingRadius_vox() + gb->boundingRadius_vox() + 1.0, deep = 0.0;
    for (int it = 0; it < 30; ++it) {
      const double mid = 0.5 * (apart + deep);
      const auto [a, b] = bodiesAt(mid);
      (nodesInside(a, b, 0.f).empty() ? apart : deep) = mid;
    }
    const auto [a, b] = bodiesAt(apart - 0.3 * unit(rng));
    std::vector<ContactRecord> records;
    test::contactOf(a, b, p, ContactMode::PerNode, &records);
    std::vector<uint32_t> found;
    for (const ContactRecord& r : records) found.push_back(r.key);
    std::sort(found.begin(), found.end());
    const std::vector<uint32_t> certain = nodesInside(a, b, -1e-3f);
    const std::vector<uint32_t> possible = nodesInside(a, b, 1e-3f);
    ++poses;
    touching += !certain.empty();
    for (uint32_t key : certain) missed += !std::binary_search(found.begin(), found.end(), key);
    for (uint32_t key : found)
      spurious += !std::binary_search(possible.begin(), possible.end(), key);
  }
  INFO("poses " << poses << " touching " << touching);
  CHECK(touching >= poses / 2);
  CHECK(missed == 0);
  CHECK(spurious == 0);
}
