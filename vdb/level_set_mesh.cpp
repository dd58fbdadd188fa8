#include "avatar/vdb/level_set_mesh.h"

#include "avatar/vdb/float_grid.h"

#include <openvdb/tools/VolumeToMesh.h>

#include <utility>

namespace avatar {

TriangleMesh zeroLevelSetMesh(const openvdb::FloatGrid& grid) {
  std::vector<openvdb::Vec3s> points;
  std::vector<openvdb::Vec3I> tris;
  std::vector<openvdb::Vec4I> quads;
  openvdb::tools::volumeToMesh(grid, points, tris, quads, 0.0, 0.0);
  TriangleMesh mesh;
  for (const auto& p : points) mesh.vertices.emplace_back(p.x(), p.y(), p.z());
  for (const auto& t : tris) mesh.triangles.push_back({int(t[0]), int(t[1]), int(t[2])});
  for (const auto& q : quads) {
    mesh.triangles.push_back({int(q[0]), int(q[1]), int(q[2])});
    mesh.triangles.push_back({int(q[0]), int(q[2]), int(q[3])});
  }
  // Orient outwards whatever winding the mesher used.
  if (enclosedVolume(mesh) < 0.0)
    for (auto& t : mesh.triangles) std::swap(t[1], t[2]);
  return mesh;
}

TriangleMesh surfaceMesh(const Avatar& avatar) {
  return zeroLevelSetMesh(*toFloatGrid(avatar.field(), avatar.originIndex()));
}

}  // namespace avatar
