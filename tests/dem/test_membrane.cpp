// The membrane alone: its enclosed volume against the cylinder's, and under a small external
// pressure with its end rows fixed, the mid-height radius shrinks as a thin elastic cylinder's,
// dR = -p R^2 / E2, with E2 = sqrt(3) k the 2-D Young's modulus of a triangular lattice of
// springs with normal and shear stiffness k (Poisson's ratio 0). And the tilting platen turns
// about the ram tip only, with the cylinder's inertia about the tip.
#include "avatar/dem/membrane.h"
#include "avatar/dem/simulation.h"
#include "avatar/dem/tilting_platen.h"
#include "avatar/vdb/avatar_builders.h"

#include <catch2/catch.hpp>

#include <cmath>

using namespace avatar;

namespace {

struct MembraneRig {
  MembraneOptions o;
  AvatarPtr sphere;
};

MembraneRig rig() {
  MembraneRig r;
  AvatarOptions ao;
  ao.material.voxelSize_m = 2.8e-5;
  ao.material.density_kg_m3 = 960;
  r.sphere = makeSphereAvatar(2 * 0.22e-3 / 2.8e-5, ao);
  r.o.sphereRadius_m = 0.5 * r.sphere->equivalentDiameter_vox() * 2.8e-5;
  r.o.radius_m = 1.5e-3;
  // A height of whole equilateral rows (so the lattice is exactly triangular), about 12 radii:
  // the shear springs resist relative radial motion of neighbouring rows, which makes a boundary
  // layer about one radius long at the fixed ends; at mid-height it has decayed to ~1 %.
  const int n = static_cast<int>(std::lround(2 * M_PI * r.o.radius_m / (2 * r.o.sphereRadius_m)));
  const double spacing = 2 * M_PI * r.o.radius_m / n;
  r.o.top_m = 48 * 0.5 * std::sqrt(3.0) * spacing;
  return r;
}

}  // namespace

TEST_CASE("membrane lattice: rows, bonds and the enclosed volume of the undeformed cylinder",
          "[dem][membrane]") {
  MembraneRig r = rig();
  Membrane m(r.o);
  CHECK(m.rings() == 49);
  CHECK(m.spheres() == std::size_t(m.rings() * m.perRing()));
  CHECK(m.triangles().size() == std::size_t(2 * m.perRing() * (m.rings() - 1)));
  const std::vector<Body> bodies = m.makeBodies(r.sphere, 0);
  CHECK(bodies.front().fixed);
  CHECK(bodies.back().fixed);
  CHECK_FALSE(bodies[m.body(5, 0)].fixed);
  CHECK(bodies[m.body(5, 0)].group == 1);
  // A regular n-gon prism of circumradius R offset inwards by r: A - r P + r^2 n tan(pi / n)
  // per unit height (the staggered rows make the facets zigzag: 0.5 %).
  const int n = m.perRing();
  const double R = r.o.radius_m, s = r.o.sphereRadius_m;
  const double area = 0.5 * n * R * R * std::sin(2 * M_PI / n) -
                      s * 2 * n * R * std::sin(M_PI / n) + s * s * n * std::tan(M_PI / n);
  CHECK(m.enclosedVolume_m3(bodies) == Approx(area * r.o.top_m).epsilon(0.005));

  // Grains touch it where one nests between three spheres: for a grain the spheres' size, four
  // touching spheres form a regular tetrahedron of edge 2r and height 2r sqrt(2/3).
  MembraneOptions nested = r.o;
  nested.nestingGrainDiameter_m = 2 * s;
  CHECK(Membrane(nested).innerDepth_m() ==
        Approx((2 * std::sqrt(2.0 / 3.0) - 1) * s).epsilon(1e-12));
  nested.nestingGrainDiameter_m = 0.2 * s;  // falls through the dimple: the tips
  CHECK(Membrane(nested).innerDepth_m() == s);
}

TEST_CASE("membrane under pressure shrinks as a thin elastic cylinder", "[dem][membrane]") {
  MembraneRig r = rig();
  Membrane m(r.o);
  SimulationOptions so;
  so.damping = {Damping::Kind::Viscous, 0.0};
  so.boundaryContact = {ContactParameters()};
  const std::vector<Body> bodies = m.makeBodies(r.sphere, 0);
  const double k = r.o.bondNormal_N_m, mass = bodies[m.body(3, 0)].mass_kg;
  // Viscous damping near critical for the membrane's breathing mode, time step well below the
  // bond's sqrt(m / 6k).
  so.damping.coefficient = 2.0 * std::sqrt(6 * k / mass) * 0.3;
  so.timeStep_s = 0.05 * std::sqrt(mass / k);
  Simulation sim(bodies, so);
  const double pressure = 50.0;  // Pa: a strain of ~0.1 %, the linear regime
  sim.setExternalForces([&](const Simulation& s, std::vector<Eigen::Vector3d>& f) {
    m.addForces(s.bodies(), pressure, f);
  });
  sim.run(30000);
  const int middle = m.rings() / 2;
  const double dr = m.ringRadius_m(sim.bodies(), middle) - r.o.radius_m;
  const double expected = -pressure * r.o.radius_m * r.o.radius_m / (std::sqrt(3.0) * k);
  INFO("mid-height radius change " << dr << " m, thin cylinder " << expected << " m");
  CHECK(dr == Approx(expected).epsilon(0.03));  // the end layer's tail and the facets
  CHECK(sim.kineticEnergy_J() < 1e-20);
  // The fixed rows did not move.
  CHECK(m.ringRadius_m(sim.bodies(), 0) == Approx(r.o.radius_m).epsilon(1e-12));
  // The radius profile (what a diagnosis compares with imaging): the inner surface per ring,
  // from the bottom, narrowed at mid-height by the thin cylinder's change and fixed at the ends.
  const std::vector<Eigen::Vector2d> profile = m.radiusProfile_m(sim.bodies());
  REQUIRE(profile.size() == std::size_t(m.rings()));
  for (std::size_t i = 1; i < profile.size(); ++i) CHECK(profile[i].x() > profile[i - 1].x());
  CHECK(profile[0].y() == Approx(r.o.radius_m - m.innerDepth_m()).epsilon(1e-12));
  CHECK(profile[std::size_t(middle)].y() - profile[0].y() == Approx(expected).epsilon(0.03));
}

TEST_CASE("tilting platen: rotation about the ram tip with the inertia about the tip",
          "[dem][membrane]") {
  TiltingPlatenOptions o;
  o.damping = 0.0;
  TiltingPlaten p(o, Eigen::Vector3d(0, 0, 0.02), -Eigen::Vector3d::UnitZ());
  const double m = p.mass_kg(), R = o.radius_m, H = o.height_m;
  CHECK(m == Approx(o.density_kg_m3 * M_PI * R * R * H));
  const double across = m * (3 * R * R + H * H) / 12 + m * H * H / 4;
  CHECK(p.inertiaAboutTip_kgm2().x() == Approx(across));
  CHECK(p.tip_m().z() == Approx(0.02 + H));
  // A pure moment about x, the ram moving down: theta = M t^2 / (2 I) while small.
  const double moment = 1e-6, dt = 1e-5, v = -0.01;
  p.setRamVelocity(Eigen::Vector3d(0, 0, v));
  const Eigen::Vector3d corner0(R, 0, 0.02);  // a point on the face's rim
  const double lever = (corner0 - p.tip_m()).norm();
  const int steps = 1000;
  for (int n = 0; n < steps; ++n)
    p.advance(Eigen::Vector3d::Zero(), Eigen::Vector3d(moment, 0, 0), dt);
  const double t = steps * dt;
  CHECK(p.tip_m().x() == 0.0);
  CHECK(p.tip_m().y() == 0.0);
  CHECK(p.tip_m().z() == Approx(0.02 + H + v * t).epsilon(1e-12));
  CHECK(p.tilt_rad() == Approx(0.5 * moment / across * t * t).epsilon(0.01));
  // Every point of the platen keeps its distance to the tip: it turned about the tip.
  CHECK((p.carried_m(corner0) - p.tip_m()).norm() == Approx(lever).epsilon(1e-12));
  CHECK(p.lateralDisplacement_m().norm() == Approx(H * std::sin(p.tilt_rad())).epsilon(0.01));
  CHECK(p.lateralDisplacement_m().y() > 0);  // +x moment tips the face (below the tip) to +y
  // A force through the tip turns nothing.
  TiltingPlaten q(o, Eigen::Vector3d(0, 0, 0.02), -Eigen::Vector3d::UnitZ());
  for (int n = 0; n < steps; ++n)
    q.advance(Eigen::Vector3d(0, 0, 5.0), Eigen::Vector3d::Zero(), dt);  // along the axis
  CHECK(q.tilt_rad() == 0.0);
}
