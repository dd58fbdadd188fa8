// The realistic form: a specimen prepared in the rigid form, fitted with the membrane and the
// tilting platen, brought to the cell pressure and loaded. The membrane holds every grain, the
// porosity it sees is the rigid form's, the contact-force stress (membrane and platen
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

  // The membrane's volume (its inner surface where a median grain nests between three spheres)
  // sees about the packing the rigid wall saw at the same pressure: 0.523 against 0.482 here,
  // where the specimen's radius is only 3.4 sphere radii and each 0.1 sphere radius of the
  // inner surface's depth moves the porosity by 0.03 (the sphere tips gave 0.38).
  const double rigidPorosity = rigid.porosity();
  const double membranePorosity = 1 - test.solidVolume_m3() / test.state().volume_m3;
  INFO("porosity rigid " << rigidPorosity << " membrane " << membranePorosity);
  CHECK(std::abs(membranePorosity - rigidPorosity) < 0.05);
  test.startLoading();

  // At the isotropic state the contact-force stress over the membrane's volume (membrane and
  // platen contacts included) equals the stresses the boundaries put on the specimen (sigma1,
  // sigma3: the moments of the platen and membrane contact forces over V); those are the cell
  // pressure and the platen's stress less what the membrane carries (the membrane correction).
  const TriaxialPoint iso = test.point();
  const Eigen::Matrix3d sigma =
      christoffersenStress_Pa(stationOf(test.simulation()).contacts, test.state().volume_m3);
  INFO("specimen sigma1 " << iso.sigma1_Pa << " sigma3 " << iso.sigma3_Pa << " platen "
                          << iso.platenStress_Pa << "; contacts zz " << sigma(2, 2) << " radial "
                          << 0.5 * (sigma(0, 0) + sigma(1, 1)));
  CHECK(sigma(2, 2) == Approx(iso.sigma1_Pa).epsilon(0.02));
  CHECK(0.5 * (sigma(0, 0) + sigma(1, 1)) == Approx(iso.sigma3_Pa).epsilon(0.02));
  CHECK(iso.cellPressure_Pa == o.cellPressure_Pa);
  CHECK(iso.platenStress_Pa == Approx(o.cellPressure_Pa).epsilon(0.02));
  CHECK(iso.sigma3_Pa < o.cellPressure_Pa);
  // The membrane's hoop stiffness and its fixed end rows (2 of 10 here) carry a good part of it.
  CHECK(iso.sigma3_Pa > 0.6 * o.cellPressure_Pa);

  const Eigen::Vector3d tip0 = test.platen().tip_m();
  // A full run: to 15 % axial strain, no grain through the membrane at any point on the way.
  std::size_t escapes = 0, loadingSteps = 0;
  TriaxialPoint p = test.point();
  while (p.axialStrain < 0.15) {
    test.stepAxial();
    if (++loadingSteps % 1000 != 0) continue;
    p = test.point();
    escapes += test.escapedGrains();
  }
  INFO("axial strain " << p.axialStrain << " ratio " << p.stressRatio << " tilt "
                       << p.platenTilt_rad << " lateral " << p.platenLateral_m);
  CHECK(escapes == 0);
  CHECK(p.stressRatio > 1.2);
  // The tip moved only along the ram; the face's lateral motion is the tilt about the tip.
  CHECK(test.platen().tip_m().x() == tip0.x());
  CHECK(test.platen().tip_m().y() == tip0.y());
  CHECK(p.platenLateral_m == Approx(test.platen().lateralDisplacement_m().norm()));
  CHECK(p.platenLateral_m ==
        Approx(test.platen().options().height_m * std::sin(p.platenTilt_rad)).epsilon(0.01));
}
