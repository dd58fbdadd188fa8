// The periodic triaxial element test: the lateral servo holds the cell pressure during loading,
// the curves' volumetric strain is the cell's, and density decides the response as in the lab:
// a dense packing (frictionless compaction) peaks and dilates, a loose one (compacted with
// friction) hardens and contracts.
#include "avatar/dem/periodic_triaxial.h"
#include "avatar/vdb/avatar_builders.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

using namespace avatar;

namespace {

PeriodicTriaxialOptions elementTest(double compactionFriction) {
  PeriodicTriaxialOptions o;
  o.grains = 100;
  o.contact.normalStiffness_N_m = 1e4;
  o.contact.shearStiffness_N_m = 1e4;
  o.contact.friction = 0.5;
  o.compactionFriction = compactionFriction;
  o.axialStrain = 0.06;
  o.axialStrainRate_1_s = 15.0;  // inertial number ~8e-4
  return o;
}

}  // namespace

TEST_CASE("periodic triaxial: servo, dense dilates and peaks, loose contracts",
          "[dem][triaxial][periodic]") {
  AvatarOptions ao;
  ao.material.voxelSize_m = 3.4e-4 / 8;
  // Four sizes (+-18 %): equal spheres crystallise in a small periodic cell and lock.
  std::vector<AvatarPtr> spheres;
  for (double d : {7.0, 8.0, 9.0, 10.0}) spheres.push_back(makeSphereAvatar(d, ao));
  const PeriodicTriaxialResult dense = runPeriodicTriaxial(spheres, elementTest(0.0));
  const PeriodicTriaxialResult loose = runPeriodicTriaxial(spheres, elementTest(0.8));
  INFO("porosity dense " << dense.porosity0 << " loose " << loose.porosity0 << "; steps "
                         << dense.isotropicSteps << " + " << dense.loadingSteps);
  CHECK(dense.porosity0 < loose.porosity0 - 0.02);
  for (const PeriodicTriaxialResult* r : {&dense, &loose}) {
    double worst = 0.0, peak = 0.0;
    for (const TriaxialPoint& p : r->points) {
      if (p.axialStrain > 0.005)
        worst = std::max(worst, std::abs(p.sigma3_Pa - p.cellPressure_Pa) / p.cellPressure_Pa);
      peak = std::max(peak, p.stressRatio);
      CHECK(p.sigma1_Pa == Approx(p.stressRatio * p.sigma3_Pa));
    }
    INFO("lateral stress off the cell pressure by at most "
         << worst << "; peak ratio " << peak << " end " << r->points.back().stressRatio);
    CHECK(worst < 0.05);
    CHECK(r->points.front().volumetricStrain == 0.0);
    CHECK(r->points.back().axialStrain >= 0.06);
  }
  double densePeak = 0.0;
  for (const TriaxialPoint& p : dense.points) densePeak = std::max(densePeak, p.stressRatio);
  const double looseEnd = loose.points.back().stressRatio;
  CHECK(dense.points.back().volumetricStrain > 0.0);  // dilation
  CHECK(loose.points.back().volumetricStrain < dense.points.back().volumetricStrain);
  CHECK(densePeak > looseEnd);

  // The dense packing reused (what a calibration does): no isotropic compression, a short
  // re-settling, the same response within the realisations' scatter.
  PeriodicTriaxialOptions again = elementTest(0.0);
  again.packing = &dense.packing;
  const PeriodicTriaxialResult reused = runPeriodicTriaxial(spheres, again);
  double reusedPeak = 0.0;
  for (const TriaxialPoint& p : reused.points) reusedPeak = std::max(reusedPeak, p.stressRatio);
  INFO("peak " << densePeak << " reused " << reusedPeak << "; steps " << reused.isotropicSteps);
  CHECK(reused.isotropicSteps == again.resettleSteps);
  CHECK(reused.porosity0 == Approx(dense.porosity0).margin(0.005));
  CHECK(reusedPeak == Approx(densePeak).epsilon(0.05));
}
