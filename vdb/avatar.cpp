#include "avatar/vdb/avatar.h"

#include "avatar/vdb/inside_extent.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace avatar {

void validate(const AvatarMaterial& m) {
  auto positive = [](double v, const char* field, const char* fix) {
    if (!(std::isfinite(v) && v > 0.0))
      throw std::invalid_argument(std::string(field) + " must be a positive number (got " +
                                  std::to_string(v) + "); " + fix);
  };
  positive(m.voxelSize_m, "voxel size (voxel_size_m)", "give the voxel edge in metres, e.g. 1.47e-5");
  positive(m.density_kg_m3, "density (density_kg_m3)", "give the grain density in kg/m3, e.g. 2650");
}

namespace {

/// See Avatar::turningRadius_vox. Principal moments along the frame's x, y, z (ascending), as
/// the integrator takes them. Why a loop of our own: Eigen gives each node's 3 x 3 eigenvalues
/// (computeDirect), nothing gives the bound itself.
float turningRadiusOf_vox(const std::vector<Eigen::Vector3f>& nodes,
                          const Eigen::Vector3d& principalMoments, float nodeExtent_vox,
                          float boundingRadius_vox, bool sphere) {
  // A sphere's moments are equal by symmetry (its level set's differ by the discretisation's
  // 1e-4, no reason to move its time step): its arm is its radius.
  if (sphere || nodes.empty() || !(nodeExtent_vox > 0.f) || !(principalMoments.minCoeff() > 0.0))
    return boundingRadius_vox;
  const Eigen::Matrix3d inverseInertia = principalMoments.cwiseInverse().asDiagonal();
  double largest = 0.0;  // max over nodes of lambda_max([p]x^T I^-1 [p]x), 1 / voxel^3
  for (const Eigen::Vector3f& node : nodes) {
    const Eigen::Vector3d p = node.cast<double>();
    Eigen::Matrix3d cross;  // [p]x: cross * n = p x n
    cross << 0.0, -p.z(), p.y(), p.z(), 0.0, -p.x(), -p.y(), p.x(), 0.0;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen;
    eigen.computeDirect(cross.transpose() * inverseInertia * cross, Eigen::EigenvaluesOnly);
    largest = std::max(largest, eigen.eigenvalues().maxCoeff());
  }
  const double arm = std::sqrt(principalMoments.minCoeff() * largest);
  return std::min(boundingRadius_vox, float(arm * boundingRadius_vox / nodeExtent_vox));
}

}  // namespace

Avatar::Avatar(SparseSdf field, const Eigen::Vector3f& originIndex,
               const std::vector<Eigen::Vector3f>& nodesFrame_vox, const AvatarMaterial& material,
               float sphereRadius_vox)
    : field_(std::move(field)),
      originIndex_(originIndex),
      material_(material),
      sphereRadius_vox_(sphereRadius_vox) {
  validate(material_);
  if (!(sphereRadius_vox >= 0.f) || !std::isfinite(sphereRadius_vox))
    throw std::invalid_argument("Avatar: sphere radius must be 0 (not a sphere) or positive");
  nodeCount_ = nodesFrame_vox.size();
  const std::size_t runs = (nodeCount_ + kClusterSize - 1) / kClusterSize;
  nodes_.assign(3 * kClusterSize * runs, 0);
  for (std::size_t slot = 0; slot < runs * kClusterSize; ++slot) {
    const Eigen::Vector3f& n = nodesFrame_vox[std::min(slot, nodeCount_ - 1)];  // pad: the last
    for (std::size_t a = 0; a < 3; ++a) {
      const long q = std::lround(double(n[int(a)]) / kNodeStep_vox);
      if (q < -32767 || q > 32767)
        throw std::length_error("Avatar: a surface node lies more than 255 voxels from the "
                                "centroid; use a coarser voxel size");
      nodes_[(slot / kClusterSize) * 3 * kClusterSize + a * kClusterSize + slot % kClusterSize] =
          int16_t(q);
    }
  }
  for (const Eigen::Vector3f& n : nodesFrame_vox) nodeExtent_vox_ = std::max(nodeExtent_vox_, n.norm());
  for (std::size_t first = 0; first < nodeCount(); first += kClusterSize) {
    const std::size_t last = std::min(nodeCount(), first + kClusterSize);
    Eigen::Vector3f lo = node(first), hi = lo;
    for (std::size_t n = first; n < last; ++n) {
      lo = lo.cwiseMin(node(n));
      hi = hi.cwiseMax(node(n));
    }
    const Eigen::Vector3f centre = 0.5f * (lo + hi);
    float radius = 0.f;
    for (std::size_t n = first; n < last; ++n) radius = std::max(radius, (node(n) - centre).norm());
    clusters_.emplace_back(centre.x(), centre.y(), centre.z(), radius * 1.0001f + 1e-4f);
  }
  clusters_.shrink_to_fit();
  const DenseSdf dense = field_.toDense();
  MassProperties mp = computeMassProperties(dense);
  if (mp.volume_vox3 <= 0.0)
    throw std::invalid_argument("Avatar: the level set has no inside (no negative values)");
  // Report mass properties in the avatar frame.
  mp.centroid_vox -= originIndex_.cast<double>();
  mass_ = mp;
  if (!nodesFrame_vox.empty()) {
    double r2 = 0.0;
    for (const Eigen::Vector3f& n : nodesFrame_vox) r2 += double(n.squaredNorm());
    const double spacing2 = 4.0 * M_PI * r2 / double(nodesFrame_vox.size()) / double(nodesFrame_vox.size());
    nodeGap_vox_ = float(spacing2 / (0.5 * equivalentDiameter_vox()));
  }
  // Every surface point lies within sqrt(3)/2 of a voxel centre whose |phi| <= sqrt(3)/2.
  const float halfDiagonal = 0.8660254f;
  float r2max = 0.f;
  for (int k = 0; k < dense.dims.z(); ++k)
    for (int j = 0; j < dense.dims.y(); ++j)
      for (int i = 0; i < dense.dims.x(); ++i) {
        const int gi = dense.lo.x() + i, gj = dense.lo.y() + j, gk = dense.lo.z() + k;
        if (std::abs(dense.at(gi, gj, gk)) > halfDiagonal) continue;
        const Eigen::Vector3f x = Eigen::Vector3f(float(gi), float(gj), float(gk)) - originIndex_;
        r2max = std::max(r2max, x.squaredNorm());
      }
  boundingRadius_vox_ = std::sqrt(r2max) + halfDiagonal;
  const InsideExtent inside = insideExtentOf(field_, originIndex_);
  insideReach_vox_ = inside.radius_vox;
  insideLo_vox_ = inside.lo - originIndex_;
  insideHi_vox_ = inside.hi - originIndex_;
  turningRadius_vox_ = turningRadiusOf_vox(nodesFrame_vox, mass_.principalMoments_vox5,
                                           nodeExtent_vox_, boundingRadius_vox_, isSphere());
}

std::vector<Eigen::Vector3f> Avatar::nodes() const {
  std::vector<Eigen::Vector3f> out(nodeCount());
  for (std::size_t n = 0; n < out.size(); ++n) out[n] = node(n);
  return out;
}

double Avatar::equivalentDiameter_vox() const { return std::cbrt(6.0 * mass_.volume_vox3 / M_PI); }

double Avatar::volume_m3() const { return mass_.volume_vox3 * std::pow(material_.voxelSize_m, 3); }

double Avatar::mass_kg(double density_kg_m3) const { return volume_m3() * density_kg_m3; }

Eigen::Vector3d Avatar::principalInertia_kgm2(double density_kg_m3) const {
  return mass_.principalMoments_vox5 * std::pow(material_.voxelSize_m, 5) * density_kg_m3;
}

std::size_t Avatar::memoryBytes() const {
  return sizeof(*this) - sizeof(SparseSdf) + field_.memoryBytes() +
         nodes_.capacity() * sizeof(int16_t) + clusters_.capacity() * sizeof(Eigen::Vector4f);
}

}  // namespace avatar
