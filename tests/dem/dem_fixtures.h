// Shared set-ups for the LS-DEM tests: sphere avatars in SI units and single-contact evaluation.
#pragma once

#include "avatar/dem/narrow_phase.h"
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
                            ContactMode mode, std::vector<ContactRecord>* recordsOut = nullptr) {
  ContactModel model(p);
  NarrowPhaseOptions o;
  o.mode = mode;
  std::vector<ContactRecord> records;
  PairResult r;
  collide(grainSide(a), grainSide(b), model, o, 1e-9, records, r);
  if (recordsOut) *recordsOut = records;
  return r;
}

}  // namespace avatar::test
