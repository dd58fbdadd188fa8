// The rigid triaxial form: the servos bring a specimen to the cell pressure and the radius servo
// holds sigma3 within 2 % while the top platen loads it (the triaxial issue's first test).
#include "avatar/dem/rigid_triaxial.h"
#include "avatar/vdb/avatar_builders.h"

#include <catch2/catch.hpp>

using namespace avatar;

TEST_CASE(
    "rigid triaxial: isotropic servo reaches the cell pressure, then holds sigma3 within 2 % under "
    "loading",
    "[dem][triaxial]") {
  AvatarOptions ao;
  ao.material.voxelSize_m = 2.8e-5;  // D50 = 0.34 mm spheres, 12 voxels across
  RigidTriaxialOptions o;
  o.grains = 200;
  o.contact.normalStiffness_N_m = 1e4;  // overlaps about 0.4 % of a diameter at 100 kPa
  o.contact.shearStiffness_N_m = 1e4;
  o.contact.friction = 0.5;
  o.maxWallSpeed_m_s = 0.1;
  o.servoGain = 2.0;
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
