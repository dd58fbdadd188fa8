// Shared set-ups for the LS-DEM tests: sphere avatars in SI units, single-contact evaluation and
// the triaxial tests' servo specimen.
#pragma once

#include "avatar/dem/narrow_phase.h"
#include "avatar/dem/rigid_triaxial.h"
#include "avatar/dem/simulation.h"
#include "avatar/vdb/avatar_builders.h"

namespace avatar::test {

/// A sphere avatar of `diameter_vox` voxels of 10 um (quartz density).
inline AvatarPtr sphereAvatar(double diameter_vox, double voxel_m = 1e-5,
                              float nodeSpacing_vox = 0.f) {
  AvatarOptions o;
  o.material.voxelSize_m = voxel_m;
  o.nodeSpacing_vox = nodeSpacing_vox;
  return makeSphereAvatar(diameter_vox, o);
}

/// The contact of two bodies as one collide() call sees it.
inline PairResult contactOf(const Body& a, const Body& b, const ContactParameters& p,
                            const NarrowPhaseOptions& o,
                            std::vector<ContactRecord>* recordsOut = nullptr) {
  ContactModel model(p);
  std::vector<ContactRecord> records;
  PairResult r;
  collide(grainSide(a), grainSide(b), model, o, 1e-9, records, r);
  if (recordsOut) *recordsOut = records;
  return r;
}

/// The same with `mode`; `analyticSpheres` false sends sphere pairs through the level sets.
inline PairResult contactOf(const Body& a, const Body& b, const ContactParameters& p,
                            ContactMode mode, std::vector<ContactRecord>* recordsOut = nullptr,
                            bool analyticSpheres = true) {
  NarrowPhaseOptions o;
  o.mode = mode;
  o.analyticSpheres = analyticSpheres;
  return contactOf(a, b, p, o, recordsOut);
}

/// The triaxial tests' servo specimen: `grains` grains, k_n = k_s = 1e4 N/m (overlaps about
/// 0.4 % of a D50 = 0.34 mm diameter at 100 kPa), grain friction `friction`, walls at most
/// 0.1 m/s at servo gain 2.
inline RigidTriaxialOptions servoTriaxialOptions(std::size_t grains, double friction) {
  RigidTriaxialOptions o;
  o.grains = grains;
  o.contact.normalStiffness_N_m = 1e4;
  o.contact.shearStiffness_N_m = 1e4;
  o.contact.friction = friction;
  o.maxWallSpeed_m_s = 0.1;
  o.servoGain = 2.0;
  return o;
}

}  // namespace avatar::test
