#include "avatar/vdb/triangle_mesh.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <map>

namespace avatar {

std::size_t openEdgeCount(const TriangleMesh& mesh) {
  std::map<std::pair<int, int>, int> uses;
  for (const auto& t : mesh.triangles)
    for (int e = 0; e < 3; ++e) {
      int a = t[e], b = t[(e + 1) % 3];
      if (a > b) std::swap(a, b);
      ++uses[{a, b}];
    }
  return std::size_t(std::count_if(uses.begin(), uses.end(), [](const auto& u) { return u.second != 2; }));
}

TriangleMesh weldVertices(const TriangleMesh& mesh) {
  TriangleMesh out;
  std::map<std::tuple<double, double, double>, int> index;
  std::vector<int> remap(mesh.vertices.size());
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
    const auto key = std::make_tuple(mesh.vertices[v].x(), mesh.vertices[v].y(), mesh.vertices[v].z());
    auto it = index.find(key);
    if (it == index.end()) {
      it = index.emplace(key, int(out.vertices.size())).first;
      out.vertices.push_back(mesh.vertices[v]);
    }
    remap[v] = it->second;
  }
  for (const auto& t : mesh.triangles) {
    const std::array<int, 3> w = {remap[std::size_t(t[0])], remap[std::size_t(t[1])], remap[std::size_t(t[2])]};
    if (w[0] != w[1] && w[1] != w[2] && w[0] != w[2]) out.triangles.push_back(w);
  }
  return out;
}

double enclosedVolume(const TriangleMesh& mesh) {
  double v6 = 0.0;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices[std::size_t(t[0])];
    const Eigen::Vector3d& b = mesh.vertices[std::size_t(t[1])];
    const Eigen::Vector3d& c = mesh.vertices[std::size_t(t[2])];
    v6 += a.dot(b.cross(c));
  }
  return v6 / 6.0;
}

}  // namespace avatar
