#include "avatar/vdb/shape/shape_statistics.h"

#include "avatar/vdb/level_set_mesh.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_3.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <cmath>
#include <stdexcept>

namespace avatar {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using HullMesh = CGAL::Surface_mesh<Kernel::Point_3>;

double convexHullVolume(const std::vector<Eigen::Vector3d>& points) {
  std::vector<Kernel::Point_3> pts;
  pts.reserve(points.size());
  for (const auto& p : points) pts.emplace_back(p.x(), p.y(), p.z());
  HullMesh hull;
  CGAL::convex_hull_3(pts.begin(), pts.end(), hull);
  return CGAL::to_double(CGAL::Polygon_mesh_processing::volume(hull));
}

}  // namespace

ShapeStatistics shapeStatistics(const TriangleMesh& mesh) {
  // Volume, first and second moments from signed tetrahedra on the origin (exact for polyhedra):
  // for a tetrahedron (0, a, b, c), integral of x x^T = det/120 (a a^T + b b^T + c c^T + s s^T).
  double v6 = 0.0, area = 0.0;
  Eigen::Vector3d m1 = Eigen::Vector3d::Zero();
  Eigen::Matrix3d m2 = Eigen::Matrix3d::Zero();
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices[std::size_t(t[0])];
    const Eigen::Vector3d& b = mesh.vertices[std::size_t(t[1])];
    const Eigen::Vector3d& c = mesh.vertices[std::size_t(t[2])];
    const double det = a.dot(b.cross(c));
    const Eigen::Vector3d s = a + b + c;
    v6 += det;
    m1 += det / 24.0 * s;
    m2 += det / 120.0 * (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
    area += 0.5 * (b - a).cross(c - a).norm();
  }
  ShapeStatistics st;
  st.volume = v6 / 6.0;
  if (!(st.volume > 0.0)) throw std::invalid_argument("shape statistics: the mesh encloses no volume (inward or open?)");
  st.area = area;
  const Eigen::Vector3d centroid = m1 / st.volume;
  const Eigen::Matrix3d covariance = m2 / st.volume - centroid * centroid.transpose();
  Eigen::Vector3d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(covariance).eigenvalues();
  // A solid ellipsoid of semi-axes a has covariance a^2 / 5 along each axis.
  st.S = 2.0 * std::sqrt(5.0 * std::max(ev[0], 0.0));
  st.I = 2.0 * std::sqrt(5.0 * std::max(ev[1], 0.0));
  st.L = 2.0 * std::sqrt(5.0 * std::max(ev[2], 0.0));
  st.flatness = st.S / st.I;
  st.elongation = st.I / st.L;
  st.sphericity = std::cbrt(M_PI) * std::pow(6.0 * st.volume, 2.0 / 3.0) / st.area;
  st.convexity = st.volume / convexHullVolume(mesh.vertices);
  return st;
}

ShapeStatistics shapeStatistics(const Avatar& avatar) { return shapeStatistics(surfaceMesh(avatar)); }

}  // namespace avatar
