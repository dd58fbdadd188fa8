// Template part of triangle_mesh.h.
#pragma once

#include <map>
#include <tuple>

namespace avatar {

template <class RadiusOfDirection>
TriangleMesh starShapedMesh(const RadiusOfDirection& radius, int n) {
  TriangleMesh mesh;
  std::map<std::tuple<int, int, int>, int> index;  // lattice point on the cube surface -> vertex
  auto vertex = [&](int i, int j, int k) {
    const auto key = std::make_tuple(i, j, k);
    auto it = index.find(key);
    if (it != index.end()) return it->second;
    const Eigen::Vector3d u =
        Eigen::Vector3d(2.0 * i / n - 1.0, 2.0 * j / n - 1.0, 2.0 * k / n - 1.0).normalized();
    mesh.vertices.push_back(radius(u) * u);
    const int id = int(mesh.vertices.size()) - 1;
    index.emplace(key, id);
    return id;
  };
  // Each face: axis a fixed at 0 or n, (b, c) the other two axes in right-handed order.
  for (int a = 0; a < 3; ++a)
    for (int side = 0; side < 2; ++side) {
      const int b = (a + 1) % 3, c = (a + 2) % 3;
      for (int p = 0; p < n; ++p)
        for (int q = 0; q < n; ++q) {
          int corner[4][3];
          const int pq[4][2] = {{p, q}, {p + 1, q}, {p + 1, q + 1}, {p, q + 1}};
          for (int m = 0; m < 4; ++m) {
            corner[m][a] = side * n;
            corner[m][b] = pq[m][0];
            corner[m][c] = pq[m][1];
          }
          int id[4];
          for (int m = 0; m < 4; ++m) id[m] = vertex(corner[m][0], corner[m][1], corner[m][2]);
          // Outward normal is +a for side 1 (b x c = a), -a for side 0.
          if (side == 1) {
            mesh.triangles.push_back({id[0], id[1], id[2]});
            mesh.triangles.push_back({id[0], id[2], id[3]});
          } else {
            mesh.triangles.push_back({id[0], id[2], id[1]});
            mesh.triangles.push_back({id[0], id[3], id[2]});
          }
        }
    }
  return mesh;
}

}  // namespace avatar
