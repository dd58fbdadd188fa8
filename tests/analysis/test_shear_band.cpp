// A synthetic shear band with known truth: grains sheared across a slab of thickness t (a step of
// the displacement smoothed over the slab, with the simple-shear rotation inside it) plus noise
// on every displacement and rotation. The band found from strain outliers and from rotation
// outliers must be the imposed plane within 1 degree and its thickness within one grain
// diameter (the targets).
#include "../test_helpers.h"
#include "analysis_fixtures.h"
#include "avatar/dem/analysis/station_pair_analysis.h"

#include <catch2/catch.hpp>

using namespace avatar;

TEST_CASE("a synthetic shear band is found within 1 degree and its thickness within one diameter",
          "[analysis]") {
  std::mt19937 rng(3);
  const double d = 3.4e-4;  // D50
  const int n = 28;
  const Station s0 = test::latticeStation(n, d, rng);
  const double theta = 55.0 * M_PI / 180, phi = 30.0 * M_PI / 180;
  const Eigen::Vector3d normal(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                               std::cos(theta));
  const Eigen::Vector3d dip(std::cos(theta) * std::cos(phi), std::cos(theta) * std::sin(phi),
                            -std::sin(theta));  // in the plane: the direction of shear
  const Eigen::Vector3d centre = Eigen::Vector3d::Constant(0.5 * (n - 1) * d);
  const double thickness = 4 * d, slip = 0.5 * d, gamma = slip / thickness;
  std::normal_distribution<double> noiseU(0.0, 0.02 * d), noiseW(0.0, 0.005);
  auto inBand = [&](const Eigen::Vector3d& x) {
    return std::abs(normal.dot(x - centre)) < 0.5 * thickness;
  };
  const Station s1 = test::moved(
      s0,
      [&](const Eigen::Vector3d& x) -> Eigen::Vector3d {
        const double ramp =
            std::clamp((normal.dot(x - centre) + 0.5 * thickness) / thickness, 0.0, 1.0);
        return slip * ramp * dip + Eigen::Vector3d(noiseU(rng), noiseU(rng), noiseU(rng));
      },
      [&](const Eigen::Vector3d& x) -> Eigen::Vector3d {
        const Eigen::Vector3d spin =
            inBand(x) ? Eigen::Vector3d(0.5 * gamma * normal.cross(dip)) : Eigen::Vector3d::Zero();
        return spin + Eigen::Vector3d(noiseW(rng), noiseW(rng), noiseW(rng));
      });
  AnalysisOptions o;
  o.grainDiameter_m = d;
  const PairAnalysis a = analyzeStationPair(s0, s1, o);
  REQUIRE(a.bandFromStrain.found);
  REQUIRE(a.bandFromRotation.found);
  INFO("strain band theta " << a.bandFromStrain.inclination_deg << " phi "
                            << a.bandFromStrain.orientation_deg << " from "
                            << a.bandFromStrain.grains << " grains; rotation band theta "
                            << a.bandFromRotation.inclination_deg << " phi "
                            << a.bandFromRotation.orientation_deg << "; thickness "
                            << a.bandThickness_m / d << " D");
  CHECK(test::angleDeg(a.bandFromStrain.normal, normal) < 1.0);
  CHECK(test::angleDeg(a.bandFromRotation.normal, normal) < 1.0);
  CHECK(a.bandFromStrain.inclination_deg == Approx(55.0).margin(1.0));
  CHECK(a.bandFromStrain.orientation_deg == Approx(30.0).margin(1.5));
  CHECK(std::abs(normal.dot(a.bandFromStrain.point_m - centre)) < 0.5 * d);
  CHECK(std::abs(a.bandThickness_m - thickness) < d);
  // Inside the band the mean deviatoric strain is simple shear's gamma / sqrt(3); far outside it
  // is the noise floor, much smaller.
  double peak = 0.0;
  for (std::size_t b = 0; b < a.profile.distance_m.size(); ++b)
    if (std::abs(a.profile.distance_m[b]) < 0.26 * d) peak = a.profile.meanStrain[b];
  CHECK(peak == Approx(gamma / std::sqrt(3.0)).epsilon(0.15));
  // Simple shear is isochoric: the band's dilatancy angle is near zero, Roscoe's angle 45 deg.
  CHECK(std::abs(a.bandDilatancy_deg) < 3.0);
  // A band given by the user is what the profile and volumes then refer to.
  BandPlane given;
  given.found = true;
  given.point_m = centre;
  given.normal = -normal;
  o.givenBand = given;
  const PairAnalysis g = analyzeStationPair(s0, s1, o);
  CHECK(g.referenceBand.inclination_deg == Approx(55.0));
  CHECK(g.referenceBand.orientation_deg == Approx(30.0));
  CHECK(std::abs(g.bandThickness_m - thickness) < d);
  CHECK(g.bandFromStrain.normal == a.bandFromStrain.normal);  // detection is unchanged
}

TEST_CASE("band angles follow the thesis's convention (fig. 4.12)", "[analysis]") {
  double theta = 0, phi = 0;
  bandAngles(Eigen::Vector3d(0, 0, 1), Eigen::Vector3d::UnitZ(), theta, phi);
  CHECK(theta == Approx(0.0).margin(1e-12));  // a horizontal band
  bandAngles(Eigen::Vector3d(0, -1, -1).normalized(), Eigen::Vector3d::UnitZ(), theta, phi);
  CHECK(theta == Approx(45.0));  // normal folded to +z: (0, 1, 1), azimuth 90 deg
  CHECK(phi == Approx(90.0));
  bandAngles(Eigen::Vector3d(1, -1, 0).normalized(), Eigen::Vector3d::UnitZ(), theta, phi);
  CHECK(theta == Approx(90.0));  // a vertical band
  CHECK(phi == Approx(315.0));
}

TEST_CASE("a thick band cut obliquely by a cylindrical specimen's wall is not tilted",
          "[analysis]") {
  // The thesis's case: a band 10 D50 thick in a specimen only ~30 D50 across, so the wall cuts
  // the slab's ends at an angle. A plane fitted to the whole patch tilts by ~3 degrees there.
  std::mt19937 rng(8);
  const double d = 3.4e-4, radius = 13 * d;
  Station s0 = test::latticeStation(46, d, rng);
  const Eigen::Vector3d axis(23 * d, 23 * d, 0);
  std::vector<GrainPose> inside;
  for (const GrainPose& g : s0.grains) {
    const Eigen::Vector3d r = g.centroid_m - axis;
    if (r.head<2>().norm() < radius && r.z() < 40 * d) inside.push_back(g);
  }
  s0.grains = inside;
  const double theta = 50.0 * M_PI / 180;
  const Eigen::Vector3d normal(std::sin(theta), 0, std::cos(theta));
  const Eigen::Vector3d dip(std::cos(theta), 0, -std::sin(theta));
  const Eigen::Vector3d centre = axis + Eigen::Vector3d(0, 0, 20 * d);
  const double thickness = 10 * d, slip = d;
  std::normal_distribution<double> noise(0.0, 0.02 * d);
  const Station s1 = test::moved(
      s0,
      [&](const Eigen::Vector3d& x) -> Eigen::Vector3d {
        const double ramp =
            std::clamp((normal.dot(x - centre) + 0.5 * thickness) / thickness, 0.0, 1.0);
        return slip * ramp * dip + Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
      },
      [](const Eigen::Vector3d&) -> Eigen::Vector3d { return Eigen::Vector3d::Zero(); });
  AnalysisOptions o;
  o.grainDiameter_m = d;
  const PairAnalysis a = analyzeStationPair(s0, s1, o);
  REQUIRE(a.bandFromStrain.found);
  INFO(s0.grains.size() << " grains; theta " << a.bandFromStrain.inclination_deg << " thickness "
                        << a.bandThickness_m / d << " D");
  CHECK(test::angleDeg(a.bandFromStrain.normal, normal) < 1.0);
  CHECK(std::abs(a.bandThickness_m - thickness) < d);
}
