// The Delaunay triangulation of grain centroids, as the analysis needs it: each point's
// neighbours (the points it shares a Delaunay edge with), whether it lies on the convex hull
// (its neighbourhood is one-sided, so its best-fit strain is less reliable), and the finite
// tetrahedra (a volume decomposition of the hull). CGAL is confined to this target: it adds
// -frounding-math and its headers to whatever includes it.
#pragma once

#include <Eigen/Core>

#include <array>
#include <vector>

namespace avatar {

struct DelaunayNeighbourhoods {
  std::vector<std::vector<int>> neighbours;    ///< per point, sorted indices
  std::vector<bool> onHull;                    ///< per point
  std::vector<std::array<int, 4>> tetrahedra;  ///< finite cells, point indices
};

/// Triangulates `points` (any units). Points that coincide with an earlier one get no
/// neighbours. Fewer than 4 non-coplanar points give empty neighbourhoods.
DelaunayNeighbourhoods delaunayNeighbourhoods(const std::vector<Eigen::Vector3d>& points);

}  // namespace avatar
