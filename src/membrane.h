// The flexible latex membrane of the 2018 study (thesis section 4.3): bonded spheres on a
// hexagonal lattice rolled into a hollow cylinder. Neighbours are joined by a normal spring (on
// the change of the bond's length) and a shear spring (on the bond's displacement across its
// direction since bonding); the cell pressure acts on every triangle of neighbouring sphere
// centres along its inward normal times its area, shared equally by its three spheres; the top
// and bottom rows are fixed to the platens. The spheres are bodies of group 1 (body.h), so they
// touch grains through the ordinary contact path with the membrane's own contact law.
#pragma once

#include "avatar/dem/body.h"

#include <Eigen/Core>

#include <array>
#include <vector>

namespace avatar {

struct MembraneOptions {
  Eigen::Vector3d axisPoint_m = Eigen::Vector3d::Zero();  ///< on the axis (vertical, z)
  double radius_m = 5e-3;  ///< of the sphere centres (specimen radius + sphere radius)
  double bottom_m = 0.0;   ///< height of the bottom row's centres
  double top_m = 0.02;     ///< height of the top row's centres
  double sphereRadius_m = 0.22e-3;
  double bondNormal_N_m = 100.0;  ///< the 2018 study's bond stiffnesses
  double bondShear_N_m = 100.0;
  double density_kg_m3 = 960.0;  ///< latex
  /// Median grain diameter, for where the grains touch the membrane (innerDepth_m); 0 = the
  /// sphere tips.
  double nestingGrainDiameter_m = 0.0;
};

class Membrane {
 public:
  /// The lattice: spheres touching around each ring (about 2 pi R / 2 r per ring), rings
  /// spaced sqrt(3)/2 of that apart and shifted by half a sphere every other ring.
  explicit Membrane(const MembraneOptions& options);

  /// The spheres as bodies (group 1, rows 0 and last fixed) with `sphere` as their avatar; the
  /// membrane then refers to them as bodies [firstBody, firstBody + spheres()).
  std::vector<Body> makeBodies(const AvatarPtr& sphere, std::size_t firstBody);

  /// Adds the bond forces and the pressure (Pa, acting inwards) to `force` (indexed by body).
  void addForces(const std::vector<Body>& bodies, double pressure_Pa,
                 std::vector<Eigen::Vector3d>& force) const;

  /// The volume enclosed by the membrane's inner surface between the planes of its end rows
  /// (m^3): the closed surface of sphere centres offset inwards by innerDepth_m().
  double enclosedVolume_m3(const std::vector<Body>& bodies) const;
  /// Depth of the inner surface inside the centre surface (m): where a grain of
  /// nestingGrainDiameter_m reaches when it rests in the dimple between three touching spheres
  /// (the sphere radius when none is given). The grains touch the membrane there, as they touch
  /// a rigid wall at its face; offsetting by the whole sphere radius instead cuts the grains
  /// nested between spheres off the volume (150 spheres in the test set-up: porosity 0.383 against
  /// the rigid form's 0.482 at the same cell pressure).
  double innerDepth_m() const;
  /// Mean distance of the sphere centres of ring `ring` from the axis (m).
  double ringRadius_m(const std::vector<Body>& bodies, int ring) const;
  /// The specimen's radius profile: per ring from the bottom, its spheres' mean height and the
  /// inner surface's distance from the axis there (ringRadius_m less innerDepth_m), in m.
  std::vector<Eigen::Vector2d> radiusProfile_m(const std::vector<Body>& bodies) const;

  std::size_t spheres() const { return reference_.size(); }
  int rings() const { return rings_; }
  int perRing() const { return perRing_; }
  std::size_t body(int ring, int k) const;  ///< body index of sphere k of a ring
  const std::vector<std::array<std::size_t, 3>>& triangles() const { return triangles_; }
  const MembraneOptions& options() const { return options_; }
  /// Reference (bonding) positions of the spheres, in body order from firstBody.
  const std::vector<Eigen::Vector3d>& referencePositions_m() const { return reference_; }
  std::size_t firstBody() const { return first_; }

 private:
  struct Bond {
    std::size_t i, j;             ///< membrane sphere indices
    Eigen::Vector3d reference_m;  ///< x_j - x_i at bonding
  };
  MembraneOptions options_;
  int rings_ = 0, perRing_ = 0;
  std::size_t first_ = 0;
  std::vector<Eigen::Vector3d> reference_;
  std::vector<Bond> bonds_;
  std::vector<std::array<std::size_t, 3>> triangles_;  ///< membrane sphere indices
};

}  // namespace avatar
