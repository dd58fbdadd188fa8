#include "avatar/vdb/avatar_builders.h"

#include "avatar/vdb/float_grid.h"
#include "avatar/vdb/level_set_mesh.h"
#include "avatar/vdb/surface_nodes.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace avatar {

namespace {

void requirePositive(double v, const char* what) {
  if (!(std::isfinite(v) && v > 0.0))
    throw std::invalid_argument(std::string(what) + " must be positive and finite (got " +
                                std::to_string(v) + ")");
}

/// Signed distance of a mesh (moved by kMeshOffset_vox) in voxel units, sampled densely.
DenseSdf denseFromMesh(const TriangleMesh& mesh, const BandWidth& band) {
  return denseFromFloatGrid(*levelSetFromMesh(mesh, band.exterior_vox + 3.f, band.interior_vox + 3.f), 2);
}

AvatarPtr finish(const DenseSdf& dense, const AvatarOptions& options,
                 std::vector<Eigen::Vector3f> nodes, float sphereRadius_vox = 0.f) {
  validate(options.material);
  SparseSdf field = SparseSdf::fromDense(dense, options.band);
  const MassProperties mp = computeMassProperties(field.toDense());
  if (mp.volume_vox3 <= 0.0) throw std::invalid_argument("the shape has no inside (no negative phi)");
  const Eigen::Vector3f origin = mp.centroid_vox.cast<float>();
  if (nodes.empty()) {
    const float spacing = options.nodeSpacing_vox > 0.f
                              ? options.nodeSpacing_vox
                              : float(std::cbrt(6.0 * mp.volume_vox3 / M_PI) / 10.0);
    nodes = seedSurfaceNodes(field, origin, spacing, options.seed);
  }
  return std::make_shared<const Avatar>(std::move(field), origin, nodes, options.material,
                                        sphereRadius_vox);
}

// A valid material and a closed, non-empty mesh (an open one has no inside).
void requireUsableMesh(const TriangleMesh& mesh_vox, const AvatarOptions& options) {
  validate(options.material);
  if (mesh_vox.triangles.empty()) throw std::invalid_argument("the mesh has no triangles");
  const std::size_t open = openEdgeCount(mesh_vox);
  if (open != 0)
    throw std::invalid_argument("the mesh is not closed: " + std::to_string(open) +
                                " edges are not shared by exactly two triangles");
}

// The mesh moved into `frame` and made an avatar; `pose` receives the frame as built.
AvatarPtr meshAvatarInFrame(const TriangleMesh& mesh_vox, const FramePose& frame,
                            const AvatarOptions& options, FramePose* pose) {
  TriangleMesh principal = mesh_vox;
  for (Eigen::Vector3d& v : principal.vertices) v = frame.axes.transpose() * (v - frame.centroid_vox);
  AvatarPtr avatar = finish(denseFromMesh(principal, options.band), options, {});
  // The avatar's origin is its own centroid: index originIndex, frame point originIndex - offset.
  const Eigen::Vector3d shift = avatar->originIndex().cast<double>() - kMeshOffset_vox;
  if (pose) *pose = FramePose{frame.centroid_vox + frame.axes * shift, frame.axes};
  return avatar;
}

}  // namespace

TriangleMesh starShapedGrainMesh(const std::function<double(const Eigen::Vector3d&)>& radius_vox) {
  double rmax = 0.0;
  for (const auto& v : starShapedMesh(radius_vox, 8).vertices) rmax = std::max(rmax, v.norm());
  requirePositive(rmax, "grain radius (voxels)");
  // Cells per cube edge so that mesh edges stay near half a voxel (1.2: the probe misses peaks).
  return starShapedMesh(radius_vox, std::max(8, int(std::ceil(M_PI * 1.2 * rmax / 2.0 / 0.5))));
}

AvatarPtr makeSphereAvatar(double diameter_vox, const AvatarOptions& options) {
  requirePositive(diameter_vox, "sphere diameter (voxels)");
  const double r = 0.5 * diameter_vox;
  const int half = int(std::ceil(r + options.band.exterior_vox + 3.0));
  DenseSdf dense(Eigen::Vector3i::Constant(-half), Eigen::Vector3i::Constant(2 * half + 1), 0.f);
  for (int k = -half; k <= half; ++k)
    for (int j = -half; j <= half; ++j)
      for (int i = -half; i <= half; ++i)
        dense.at(i, j, k) = float(std::sqrt(double(i * i + j * j + k * k)) - r);
  // Centred on a lattice point, the grid is symmetric: its centroid is the sphere's centre.
  return finish(dense, options, {}, float(r));
}

AvatarPtr makeStarShapedAvatar(const std::function<double(const Eigen::Vector3d&)>& radius_vox,
                               const AvatarOptions& options) {
  return makeMeshAvatar(starShapedGrainMesh(radius_vox), options);
}

AvatarPtr makeEllipsoidAvatar(const Eigen::Vector3d& a, const AvatarOptions& options) {
  for (int i = 0; i < 3; ++i) requirePositive(a[i], "ellipsoid semi-axis (voxels)");
  return makeStarShapedAvatar(
      [a](const Eigen::Vector3d& u) {
        return 1.0 / std::sqrt(u.cwiseQuotient(a).squaredNorm());
      },
      options);
}

AvatarPtr makeSuperquadricAvatar(const Eigen::Vector3d& a, double e1, double e2,
                                 const AvatarOptions& options) {
  for (int i = 0; i < 3; ++i) requirePositive(a[i], "superquadric semi-axis (voxels)");
  requirePositive(e1, "superquadric exponent e1");
  requirePositive(e2, "superquadric exponent e2");
  // Inside-outside function F is homogeneous of degree 2/e1, so r(u) = F(u)^(-e1/2).
  return makeStarShapedAvatar(
      [a, e1, e2](const Eigen::Vector3d& u) {
        const double fx = std::pow(std::abs(u.x() / a.x()), 2.0 / e2);
        const double fy = std::pow(std::abs(u.y() / a.y()), 2.0 / e2);
        const double fz = std::pow(std::abs(u.z() / a.z()), 2.0 / e1);
        const double F = std::pow(fx + fy, e2 / e1) + fz;
        return std::pow(F, -e1 / 2.0);
      },
      options);
}

AvatarPtr makeMeshAvatar(const TriangleMesh& mesh_vox, const AvatarOptions& options, FramePose* pose) {
  requireUsableMesh(mesh_vox, options);
  // Pass 1: mass properties where the mesh lies; pass 2: the mesh moved into its principal frame.
  const MassProperties mp = computeMassProperties(denseFromMesh(mesh_vox, options.band));
  if (mp.volume_vox3 <= 0.0) throw std::invalid_argument("the mesh encloses no voxel");
  return meshAvatarInFrame(mesh_vox, FramePose{mp.centroid_vox - kMeshOffset_vox, mp.principalAxes},
                           options, pose);
}

AvatarPtr makeMeshAvatarInFrame(const TriangleMesh& mesh_vox, const FramePose& frame,
                                const AvatarOptions& options, FramePose* pose) {
  requireUsableMesh(mesh_vox, options);
  return meshAvatarInFrame(mesh_vox, frame, options, pose);
}

AvatarPtr makeDenseSdfAvatar(const DenseSdf& sdf, const AvatarOptions& options,
                             const std::vector<Eigen::Vector3f>& nodesFrame_vox) {
  if (sdf.values.size() != std::size_t(sdf.dims.prod()) || sdf.values.empty())
    throw std::invalid_argument("dense SDF: the number of values does not match its dimensions");
  return finish(sdf, options, nodesFrame_vox);
}

double superquadricVolume(const Eigen::Vector3d& a, double e1, double e2) {
  auto beta = [](double x, double y) { return std::exp(std::lgamma(x) + std::lgamma(y) - std::lgamma(x + y)); };
  return 2.0 * a.prod() * e1 * e2 * beta(e1 / 2.0 + 1.0, e1) * beta(e2 / 2.0, e2 / 2.0);
}

Eigen::Vector3d superquadricMoments(const Eigen::Vector3d& a, double e1, double e2) {
  auto beta = [](double x, double y) { return std::exp(std::lgamma(x) + std::lgamma(y) - std::lgamma(x + y)); };
  const double k = 0.5 * a.prod() * e1 * e2;
  const double pxy = beta(1.5 * e2, 0.5 * e2) * beta(0.5 * e1, 2.0 * e1 + 1.0);
  const double pz = 4.0 * beta(0.5 * e2, 0.5 * e2 + 1.0) * beta(1.5 * e1, e1 + 1.0);
  const double a2 = a.x() * a.x(), b2 = a.y() * a.y(), c2 = a.z() * a.z();
  return Eigen::Vector3d(k * (b2 * pxy + c2 * pz), k * (a2 * pxy + c2 * pz), k * (a2 + b2) * pxy);
}

}  // namespace avatar
