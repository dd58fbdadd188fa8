#include "avatar/vdb/level_set_mesh.h"

#include "avatar/vdb/float_grid.h"

#include <openvdb/tools/MeshToVolume.h>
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

openvdb::FloatGrid::Ptr levelSetFromMesh(const TriangleMesh& mesh, float exterior_vox, float interior_vox) {
  ensureOpenVdbInitialized();
  std::vector<openvdb::Vec3s> points;
  points.reserve(mesh.vertices.size());
  for (const Eigen::Vector3d& w : mesh.vertices) {
    const Eigen::Vector3d v = w + kMeshOffset_vox;
    points.emplace_back(float(v.x()), float(v.y()), float(v.z()));
  }
  std::vector<openvdb::Vec3I> tris;
  tris.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) tris.emplace_back(unsigned(t[0]), unsigned(t[1]), unsigned(t[2]));
  const auto xform = openvdb::math::Transform::createLinearTransform(1.0);
  return openvdb::tools::meshToSignedDistanceField<openvdb::FloatGrid>(
      *xform, points, tris, std::vector<openvdb::Vec4I>(), exterior_vox, interior_vox);
}

TriangleMesh surfaceMesh(const Avatar& avatar) {
  return zeroLevelSetMesh(*toFloatGrid(avatar.field(), avatar.originIndex()));
}

}  // namespace avatar
