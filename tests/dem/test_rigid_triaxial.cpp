// The rigid triaxial form: the servos bring a specimen to the cell pressure and the radius servo
// holds sigma3 within 2 % while the top platen loads it (the triaxial issue's first test).
#include "avatar/dem/rigid_triaxial.h"
#include "avatar/vdb/avatar_builders.h"
#include "dem_fixtures.h"

#include <catch2/catch.hpp>

using namespace avatar;

TEST_CASE(
    "rigid triaxial: isotropic servo reaches the cell pressure, then holds sigma3 within 2 % under "
    "loading",
    "[dem][triaxial]") {
  AvatarOptions ao;
  ao.material.voxelSize_m = 2.8e-5;  // D50 = 0.34 mm spheres, 12 voxels across
  RigidTriaxialOptions o = test::servoTriaxialOptions(200, 0.5);
  RigidTriaxial test({makeSphereAvatar(12, ao)}, o);
  bool reached = false;
  const std::size_t steps = test.compactIsotropically(0.01, 500, 20000, reached);
  INFO("isotropic steps " << steps);
  REQUIRE(reached);
  const double h0 = test.state().height_m;
  test.startLoading();
  double worst = 0.0;
  for (int n = 0; n < 6000; ++n) {
    test.stepAxial();
    const TriaxialState s = test.state();
    if (n >= 1000) worst = std::max(worst, std::abs(s.sigma3_Pa / o.cellPressure_Pa - 1));
  }
  const TriaxialState end = test.state();
  CHECK(worst < 0.02);
  CHECK(1 - end.height_m / h0 ==
        Approx(1 - std::exp(-o.axialStrainRate_1_s * 6000 * test.simulation().options().timeStep_s))
            .epsilon(0.01));
  CHECK(end.sigma1_Pa > 1.1 * end.sigma3_Pa);  // the specimen carries a deviator
  // The curves as the lab reports them, from the same boundary measurements.
  const TriaxialPoint p = test.point();
  CHECK(p.axialStrain == Approx(1 - end.height_m / h0));
  CHECK(p.q_Pa == Approx(end.sigma1_Pa - end.sigma3_Pa));
  CHECK(p.p_Pa == Approx((end.sigma1_Pa + 2 * end.sigma3_Pa) / 3));
  CHECK(p.stressRatio == Approx(end.sigma1_Pa / end.sigma3_Pa));
  CHECK(p.porosity == Approx(1 - test.solidVolume_m3() / end.volume_m3));
  CHECK(p.porosity > 0.3);
  CHECK(p.porosity < 0.6);
  CHECK(p.inertialNumber < 1e-3);
}

namespace {

struct Curve {
  std::vector<TriaxialPoint> points;
  double porosity0 = 0.0;
  /// Mean stress ratio over axial strains in [from, to).
  double meanRatio(double from, double to) const {
    double sum = 0.0;
    int n = 0;
    for (const TriaxialPoint& p : points)
      if (p.axialStrain >= from && p.axialStrain < to) {
        sum += p.stressRatio;
        ++n;
      }
    return n ? sum / n : 0.0;
  }
};

// The README's default test on 200 spheres: compacted without friction (dense) or with the
// loading friction (loose), then loaded to 8 % axial strain. The spheres go through their
// 12-voxel level sets, as when this test was written: with sphere pairs in closed form (exact
// spheres, no facets) the same specimens measured porosity 0.459 / 0.489, the dense one ended
// at -0.12 % volumetric strain and the loose one softened (3.28 early, 2.21 at the end), which
// this test's expectations do not hold for (not yet understood; issue 7's note).
Curve sphereTriaxial(double compactionFriction) {
  AvatarOptions ao;
  ao.material.voxelSize_m = 3.4e-4 / 12;
  RigidTriaxialOptions o = test::servoTriaxialOptions(200, 0.5);
  o.analyticSpheres = false;
  o.grainsAcross = 6;
  o.compactionFriction = compactionFriction;
  o.axialStrainRate_1_s = 5.0;
  RigidTriaxial test({makeSphereAvatar(12, ao)}, o);
  bool reached = false;
  test.compactIsotropically(0.01, 500, 100000, reached);
  REQUIRE(reached);
  test.startLoading();
  Curve c;
  c.porosity0 = test.point().porosity;
  for (std::size_t n = 1; c.points.empty() || c.points.back().axialStrain < 0.08; ++n) {
    test.stepAxial();
    if (n % 50 == 0) c.points.push_back(test.point());
  }
  return c;
}

}  // namespace

TEST_CASE("dense specimen: peak, softening and dilation, loose: hardening and contraction",
          "[dem][triaxial][slow]") {
  const Curve dense = sphereTriaxial(0.0), loose = sphereTriaxial(0.5);
  INFO("porosity dense " << dense.porosity0 << " loose " << loose.porosity0);
  CHECK(dense.porosity0 < loose.porosity0 - 0.03);
  // Dense: the stress ratio peaks before 5 % and falls by more than 10 % after; it dilates.
  const double densePeak = dense.meanRatio(0.025, 0.045), denseEnd = dense.meanRatio(0.06, 0.08);
  INFO("dense ratio at the peak " << densePeak << ", at the end " << denseEnd
                                  << "; volumetric strain "
                                  << dense.points.back().volumetricStrain);
  CHECK(denseEnd < 0.9 * densePeak);
  CHECK(dense.points.back().volumetricStrain > 0.005);
  // Loose: the ratio keeps rising (the end above the early part) and it contracts.
  const double looseEarly = loose.meanRatio(0.025, 0.045), looseEnd = loose.meanRatio(0.06, 0.08);
  INFO("loose ratio early " << looseEarly << ", at the end " << looseEnd << "; volumetric strain "
                            << loose.points.back().volumetricStrain);
  CHECK(looseEnd > 1.05 * looseEarly);
  CHECK(loose.points.back().volumetricStrain < -0.02);
}

TEST_CASE("target porosity by friction control: reached within 0.01, impossible targets refused",
          "[dem][triaxial][slow]") {
  AvatarOptions ao;
  ao.material.voxelSize_m = 3.4e-4 / 12;
  RigidTriaxialOptions o = test::servoTriaxialOptions(120, 0.5);
  o.grainsAcross = 5;
  o.maxWallSpeed_m_s = 0.3;  // a quicker compaction: this test runs several
  const std::vector<AvatarPtr> library = {makeSphereAvatar(12, ao)};
  double friction = -1.0;
  // Between the frictionless (densest) and the frictional packing of this specimen.
  const std::unique_ptr<RigidTriaxial> s = compactToPorosity(library, o, 0.48, 0.01, 5, friction);
  INFO("friction " << friction << " porosity " << s->porosity());
  CHECK(std::abs(s->porosity() - 0.48) <= 0.01);
  CHECK(friction > 0.0);
  CHECK(friction < 1.0);
  CHECK_THROWS_WITH(compactToPorosity(library, o, 0.30, 0.005, 6, friction),
                    Catch::Contains("impossible") && Catch::Contains("densest"));
}
