// The realistic form: a specimen prepared in the rigid form, fitted with the membrane and the
// tilting platen, brought to the cell pressure and loaded. The membrane holds every grain, the
// radial stress is the membrane's pressure, the contact-force stress (membrane and platen
// contacts as the boundary) matches the boundary stresses, and the platen turns only about the
// ram tip.
#include "avatar/dem/analysis/contact_stress.h"
#include "avatar/dem/analysis/simulation_station.h"
#include "avatar/dem/membrane_triaxial.h"
#include "avatar/vdb/avatar_builders.h"
#include "dem_fixtures.h"

#include <catch2/catch.hpp>

using namespace avatar;

TEST_CASE(
    "membrane triaxial: pressure held by the membrane, no grain escapes, platen about the tip",
    "[dem][membrane][triaxial]") {
  AvatarOptions ao;
  ao.material.voxelSize_m = 2.8e-5;  // D50 = 0.34 mm spheres
  RigidTriaxialOptions o = test::servoTriaxialOptions(150, 0.5);
  o.axialStrainRate_1_s = 5.0;
  RigidTriaxial rigid({makeSphereAvatar(12, ao)}, o);
  bool reached = false;
  rigid.compactIsotropically(0.01, 500, 30000, reached);
  REQUIRE(reached);

  MembraneTriaxialOptions mo = publishedMembraneOptions();
  mo.membraneContact.normalStiffness_N_m = o.contact.normalStiffness_N_m;
  mo.platenContact.normalStiffness_N_m = o.contact.normalStiffness_N_m;
  mo.platenContact.shearStiffness_N_m = o.contact.shearStiffness_N_m;
  MembraneTriaxial test(rigid, o, mo);
  INFO("membrane " << test.membrane().rings() << " rings of " << test.membrane().perRing());
  const std::size_t steps = test.compactIsotropically(0.02, 500, 30000, reached);
  INFO("membrane isotropic steps " << steps);
  REQUIRE(reached);
  CHECK(test.escapedGrains() == 0);

  // At the isotropic state the contact-force stress over the membrane's volume (membrane and
  // platen contacts included) equals the boundary stresses: axially the platen's force over the
  // mean section V / H; radially the moment of the membrane's push on the grains, sum f_r r / 2V
  // (the traction side of sigma V = sum F (x) d). That push is the cell pressure less what the
  // membrane's own hoop stiffness carries (the lab's membrane correction; large in a specimen
  // this thin).
  const TriaxialState s = test.state();
  const Station station = stationOf(test.simulation());
  const Eigen::Matrix3d sigma = christoffersenStress_Pa(station.contacts, s.volume_m3);
  double push = 0.0;
  const Eigen::Vector3d axis = test.membrane().options().axisPoint_m;
  for (const StationContact& c : station.contacts) {
    if (c.b > -1 - int64_t(test.simulation().walls().size())) continue;  // membrane contacts only
    Eigen::Vector3d radial = c.point_m - axis;
    radial.z() = 0;
    push -= c.force_N.dot(radial.normalized()) * radial.norm();
  }
  const double radialBoundary = push / (2 * s.volume_m3);
  INFO("sigma1 " << s.sigma1_Pa << " contacts zz " << sigma(2, 2) << " radial "
                 << 0.5 * (sigma(0, 0) + sigma(1, 1)) << " membrane push " << radialBoundary);
  CHECK(sigma(2, 2) == Approx(s.sigma1_Pa).epsilon(0.06));
  CHECK(0.5 * (sigma(0, 0) + sigma(1, 1)) == Approx(radialBoundary).epsilon(0.05));

  test.startLoading();
  const Eigen::Vector3d tip0 = test.platen().tip_m();
  for (int n = 0; n < 8000; ++n) test.stepAxial();
  const TriaxialPoint p = test.point();
  INFO("axial strain " << p.axialStrain << " ratio " << p.stressRatio << " tilt "
                       << p.platenTilt_rad << " lateral " << p.platenLateral_m);
  CHECK(test.escapedGrains() == 0);
  CHECK(p.sigma3_Pa == o.cellPressure_Pa);
  CHECK(p.stressRatio > 1.2);
  CHECK(p.axialStrain > 0.02);
  // The tip moved only along the ram; the face's lateral motion is the tilt about the tip.
  CHECK(test.platen().tip_m().x() == tip0.x());
  CHECK(test.platen().tip_m().y() == tip0.y());
  CHECK(p.platenLateral_m == Approx(test.platen().lateralDisplacement_m().norm()));
  CHECK(p.platenLateral_m ==
        Approx(test.platen().options().height_m * std::sin(p.platenTilt_rad)).epsilon(0.01));
}
