// A closed triangle mesh (vertex positions in voxel units unless said otherwise).
#pragma once

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <vector>

namespace avatar {

struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> triangles;  ///< counter-clockwise seen from outside
};

/// Number of edges not shared by exactly two triangles (0 for a closed, manifold mesh).
std::size_t openEdgeCount(const TriangleMesh& mesh);

/// Merges vertices with identical coordinates (STL stores each triangle's corners separately).
TriangleMesh weldVertices(const TriangleMesh& mesh);

/// Enclosed volume by the divergence theorem (positive for outward-facing triangles).
double enclosedVolume(const TriangleMesh& mesh);

/// Mesh of a star-shaped surface r(u) about the origin: a cube-sphere grid with n cells per cube
/// edge, so the mesh is closed and its triangles nearly uniform.
template <class RadiusOfDirection>
TriangleMesh starShapedMesh(const RadiusOfDirection& radius, int n);

}  // namespace avatar

#include "avatar/vdb/triangle_mesh_impl.h"
