// Shape descriptors of a grain as the Sand Atlas reports them: axis lengths L >= I >= S, flatness
// S/I, elongation I/L, true sphericity and convexity. CGAL computes the convex hull, so this lives
// in its own target (avatar_shape) and CGAL's -frounding-math stays out of the rest.
#pragma once

#include "avatar/vdb/avatar.h"
#include "avatar/vdb/level_set_mesh.h"
#include "avatar/vdb/triangle_mesh.h"

namespace avatar {

struct ShapeStatistics {
  double volume = 0.0;   ///< same length unit as the input, cubed
  double area = 0.0;     ///< surface area of the mesh
  double L = 0.0, I = 0.0, S = 0.0;  ///< full axis lengths of the inertia-equivalent ellipsoid
  double flatness = 0.0;    ///< S / I
  double elongation = 0.0;  ///< I / L
  double sphericity = 0.0;  ///< pi^(1/3) (6 V)^(2/3) / A (1 for a sphere)
  double convexity = 0.0;   ///< V / V(convex hull)
};

/// From a closed, outward-oriented triangle mesh (exact polyhedral integrals, CGAL hull).
ShapeStatistics shapeStatistics(const TriangleMesh& mesh);

/// From an avatar: its zero level set meshed by OpenVDB (tools::volumeToMesh), voxel units.
ShapeStatistics shapeStatistics(const Avatar& avatar);

}  // namespace avatar
