// The Christoffersen average stress: a two-contact example computed by hand, and a DEM specimen
// at equilibrium inside rigid walls, whose contact stress (wall contacts included, eq. 4.5) must
// equal the stresses the walls measure within 2 %. Also the principal stresses, the mobilised
// friction and dilatancy angles and the two band-inclination predictions in closed form.
#include "../dem/dem_fixtures.h"
#include "avatar/dem/analysis/contact_stress.h"
#include "avatar/dem/analysis/simulation_station.h"
#include "avatar/dem/rigid_triaxial.h"
#include "avatar/vdb/avatar_builders.h"

#include <catch2/catch.hpp>

using namespace avatar;

TEST_CASE("Christoffersen stress of a two-contact example equals the hand computation",
          "[analysis]") {
  // Contact 1: 2 N along x on grain 0 from grain 1, branch (1e-3, 0, 0).
  // Contact 2: force (0, 1, 1) N on grain 0 from a wall, branch (0, 0, 2e-3) (contact -> centroid).
  std::vector<StationContact> c(2);
  c[0] = {0, 1, {0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {1e-3, 0, 0}};
  c[1] = {0, -1, {0, 0, 0}, Eigen::Vector3d(0, 1, 1).normalized(), {0, 1, 1}, {0, 0, 2e-3}};
  const double v = 1e-8;
  const Eigen::Matrix3d s = christoffersenStress_Pa(c, v);
  // By hand: F (x) d summed = [[2e-3,0,0],[0,0,2e-3],[0,0,2e-3]], divided by 1e-8 m^3.
  Eigen::Matrix3d expected;
  expected << 2e5, 0, 0,  //
      0, 0, 2e5,          //
      0, 0, 2e5;
  CHECK((s - expected).norm() < 1e-9 * expected.norm());
  const Eigen::Matrix3d onlyGrains =
      christoffersenStress_Pa(c, v, [](const StationContact& k) { return k.b >= 0; });
  CHECK(onlyGrains(0, 0) == Approx(2e5));
  CHECK(onlyGrains.norm() == Approx(2e5));
  CHECK_THROWS_AS(christoffersenStress_Pa(c, 0.0), std::invalid_argument);
}

TEST_CASE("principal stresses, friction and dilatancy angles, band inclination predictions",
          "[analysis]") {
  // Triaxial state sigma1 = 300 kPa along z, sigma3 = 100 kPa: sin phi = 200 / 400, phi = 30.
  const Eigen::Matrix3d s = Eigen::Vector3d(1e5, 1e5, 3e5).asDiagonal();
  const PrincipalStress p = principalStress(s, Eigen::Vector3d::UnitZ());
  CHECK(p.values_Pa(0) == Approx(3e5));
  CHECK(p.values_Pa(2) == Approx(1e5));
  CHECK(p.sigma1Inclination_deg == Approx(0.0).margin(1e-9));
  CHECK(p.mobilisedFriction_deg == Approx(30.0));
  CHECK(mohrCoulombInclination_deg(30.0) == Approx(60.0));
  // The same state rotated by 20 degrees about y: sigma1 inclined 20 degrees from z.
  const Eigen::Matrix3d r = Eigen::AngleAxisd(20 * M_PI / 180, Eigen::Vector3d::UnitY()).matrix();
  CHECK(principalStress(r * s * r.transpose(), Eigen::Vector3d::UnitZ()).sigma1Inclination_deg ==
        Approx(20.0));
  // Plane-strain increment, extension positive: eps1 = -0.01 (compression), eps3 = +0.015:
  // compression positive d1 = 0.01, d3 = -0.015, sin psi = -(d1 + d3) / (d1 - d3) = 0.2.
  const Eigen::Matrix3d e = Eigen::Vector3d(0.015, 0.0, -0.01).asDiagonal();
  CHECK(dilatancyAngle_deg(e) == Approx(std::asin(0.2) * 180 / M_PI));
  CHECK(roscoeInclination_deg(dilatancyAngle_deg(e)) ==
        Approx(45 + 0.5 * std::asin(0.2) * 180 / M_PI));
}

TEST_CASE("contact stress of a specimen in equilibrium equals the boundary stresses within 2 %",
          "[analysis][dem]") {
  AvatarOptions ao;
  ao.material.voxelSize_m = 2.8e-5;  // D50 = 0.34 mm spheres
  RigidTriaxialOptions o = test::servoTriaxialOptions(120, 0.3);
  o.cellPressure_Pa = 1e5;
  RigidTriaxial test({makeSphereAvatar(12, ao)}, o);
  bool reached = false;
  test.compactIsotropically(0.005, 2000, 40000, reached);
  REQUIRE(reached);
  const TriaxialState b = test.state();
  const Station station = stationOf(test.simulation());
  const Eigen::Matrix3d s = christoffersenStress_Pa(station.contacts, b.volume_m3);
  INFO("boundary sigma1 " << b.sigma1_Pa << " sigma3 " << b.sigma3_Pa << "; contacts " << s(2, 2)
                          << " " << s(0, 0) << " " << s(1, 1));
  CHECK(s(2, 2) == Approx(b.sigma1_Pa).epsilon(0.02));
  CHECK(0.5 * (s(0, 0) + s(1, 1)) == Approx(b.sigma3_Pa).epsilon(0.02));
  // Grain-grain contacts alone miss the wall layer's share: the wall terms are needed.
  const Eigen::Matrix3d inner = christoffersenStress_Pa(
      station.contacts, b.volume_m3, [](const StationContact& c) { return c.b >= 0; });
  CHECK(inner(2, 2) < 0.97 * b.sigma1_Pa);
}
