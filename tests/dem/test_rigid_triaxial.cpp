// The rigid triaxial form: the servos bring a specimen to the cell pressure and the radius servo
// holds sigma3 within 2 % while the top platen loads it (the triaxial issue's first test).
#include "avatar/dem/rigid_triaxial.h"
#include "avatar/vdb/avatar_builders.h"
#include "dem_fixtures.h"

#include <catch2/catch.hpp>

#include <algorithm>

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
  /// The highest stress ratio before axial strain `to`.
  double peakRatio(double to) const {
    double peak = 0.0;
    for (const TriaxialPoint& p : points)
      if (p.axialStrain < to) peak = std::max(peak, p.stressRatio);
    return peak;
  }
};

// 200 spheres of 10, 12 and 14 voxels (D50 0.34 mm) in the rigid cylinder: compacted without
// friction (dense) or with the loading friction (loose), then loaded to 8 % axial strain.
// Polydisperse: 200 equal spheres order against the smooth walls and platens, and packed dense
// (porosity 0.459) they neither dilated (-0.12 %) nor packed 0.03 denser than loose ones (0.489).
// Measured here (the 12-voxel level sets; the seed shuffles the sizes over the lattice sites):
// dense, seeds 1 / 2 / 3, porosity 0.435 / 0.441 / 0.438, peak 2.49 / 2.52 / 2.73, at the end
// 2.44 / 1.98 / 2.48, +2.1 / +1.9 / +4.1 %: how far one 200-grain specimen softens by 8 % is
// its own (2-21 %); loose, seed 1: 0.488, 1.32 early, 1.51 at the end, -3.9 % (seeds 2 and 3
// alike). Before the shuffle every seed packed the sizes in site order: dense 0.432, 2.52 ->
// 2.32, +2.6 %.
Curve sphereTriaxial(double compactionFriction, uint32_t seed = 1) {
  AvatarOptions ao;
  ao.material.voxelSize_m = 3.4e-4 / 12;
  RigidTriaxialOptions o = test::servoTriaxialOptions(200, 0.5);
  o.grainsAcross = 6;
  o.compactionFriction = compactionFriction;
  o.seed = seed;
  o.axialStrainRate_1_s = 5.0;
  RigidTriaxial test({makeSphereAvatar(10, ao), makeSphereAvatar(12, ao), makeSphereAvatar(14, ao)},
                     o);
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
  const Curve loose = sphereTriaxial(0.5);
  // Dense: the stress ratio peaks before 5 % and, over three realisations, has fallen by more
  // than 5 % at the end; each dilates by more than 1 %.
  double densePeak = 0.0, denseEnd = 0.0;
  for (const uint32_t seed : {1u, 2u, 3u}) {
    const Curve dense = sphereTriaxial(0.0, seed);
    INFO("seed " << seed << ": porosity dense " << dense.porosity0 << " loose " << loose.porosity0
                 << "; dense ratio at the peak " << dense.peakRatio(0.05) << ", at the end "
                 << dense.meanRatio(0.06, 0.08) << "; volumetric strain "
                 << dense.points.back().volumetricStrain);
    CHECK(dense.porosity0 < loose.porosity0 - 0.015);
    CHECK(dense.points.back().volumetricStrain > 0.01);
    densePeak += dense.peakRatio(0.05) / 3;
    denseEnd += dense.meanRatio(0.06, 0.08) / 3;
  }
  INFO("dense, mean of 3: ratio at the peak " << densePeak << ", at the end " << denseEnd);
  CHECK(denseEnd < 0.95 * densePeak);
  // Loose: the ratio keeps rising (the end above the early part) and it contracts.
  const double looseEarly = loose.meanRatio(0.025, 0.045), looseEnd = loose.meanRatio(0.06, 0.08);
  INFO("loose ratio early " << looseEarly << ", at the end " << looseEnd << "; volumetric strain "
                            << loose.points.back().volumetricStrain);
  CHECK(looseEnd > 1.05 * looseEarly);
  CHECK(loose.points.back().volumetricStrain < 0.0);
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
