#include "avatar/dem/contact_side.h"

#include <Eigen/Geometry>

#include <cmath>
#include <limits>

namespace avatar {
namespace {

/// A world point in the index coordinates of a grain side's level set (voxels).
Eigen::Vector3f indexPoint(const ContactSide& side, const Eigen::Vector3d& p_m) {
  const double voxel = side.avatar->voxelSize_m();
  return (side.rotation.transpose() * (p_m - side.position_m) / voxel).cast<float>() +
         side.avatar->originIndex();
}

}  // namespace

ContactSide grainSide(const Body& body, const Eigen::Vector3d& shift_m,
                      const Eigen::Vector3d& imageVelocity_m_s) {
  ContactSide s;
  s.avatar = body.avatar.get();
  s.rotation = body.orientation.toRotationMatrix();
  s.position_m = body.position_m + shift_m;
  s.velocity_m_s = body.velocity_m_s + imageVelocity_m_s;
  s.angularVelocity_rad_s = body.angularVelocity_rad_s();
  s.mass_kg = body.mass_kg;
  s.infiniteMass = body.fixed;
  return s;
}

ContactSide wallSide(const Wall& wall) {
  ContactSide s;
  s.wall = &wall;
  s.position_m = wall.point_m;
  s.velocity_m_s = wall.velocity_m_s;
  s.angularVelocity_rad_s = wall.angularVelocity_rad_s;
  s.infiniteMass = true;
  return s;
}

SideSample sampleSide(const ContactSide& side, SparseSdf::Accessor* acc, const Eigen::Vector3d& p) {
  SideSample out;
  if (side.wall) {
    out.phi_m = side.wall->phi_m(p, out.normal);
    return out;
  }
  const double voxel = side.avatar->voxelSize_m();
  const Eigen::Vector3f local = indexPoint(side, p);
  const PhiGrad s = acc->sample(local.x(), local.y(), local.z());
  out.phi_m = double(s.phi) * voxel;
  const Eigen::Vector3d g(s.grad[0], s.grad[1], s.grad[2]);
  const double n = g.norm();
  out.normal = side.rotation * (n > 0.0 ? Eigen::Vector3d(g / n) : Eigen::Vector3d::UnitZ());
  out.outsideBand = s.outsideBand;
  return out;
}

double curvatureRadius_m(const ContactSide& side, SparseSdf::Accessor& acc,
                         const Eigen::Vector3d& p) {
  if (side.wall) return wallCurvatureRadius_m(*side.wall);
  const double voxel = side.avatar->voxelSize_m();
  const Eigen::Vector3f c = indexPoint(side, p);
  // For a signed distance, div grad phi = k1 + k2 comes from the two tangential directions alone
  // (d2 phi / dn2 = 0), and tangential steps stay inside the stored band, where steps along the
  // normal would leave it.
  const PhiGrad at = acc.sample(c.x(), c.y(), c.z());
  const Eigen::Vector3f n = Eigen::Vector3f(at.grad[0], at.grad[1], at.grad[2]).normalized();
  const Eigen::Vector3f t1 = n.unitOrthogonal(), t2 = n.cross(t1);
  // Two voxels apart each way: the gradient's own error (~1e-3) then costs about 1 % of the
  // curvature of a 23-voxel radius; the offset points leave the surface by only h^2 / (2 R).
  constexpr float h = 2.f;
  double divergence = 0.0;  // 1/voxel
  for (const Eigen::Vector3f& t : {t1, t2}) {
    const Eigen::Vector3f plus = c + h * t, minus = c - h * t;
    const PhiGrad gp = acc.sample(plus.x(), plus.y(), plus.z());
    const PhiGrad gm = acc.sample(minus.x(), minus.y(), minus.z());
    divergence += 0.5 / double(h) *
                  double(t.dot(Eigen::Vector3f(gp.grad[0] - gm.grad[0], gp.grad[1] - gm.grad[1],
                                               gp.grad[2] - gm.grad[2])));
  }
  if (!(divergence > 1e-6)) return std::numeric_limits<double>::infinity();
  return 2.0 / divergence * voxel;
}

double wallCurvatureRadius_m(const Wall& wall) {
  if (wall.shape == Wall::Shape::Plane || wall.grainsInside)
    return std::numeric_limits<double>::infinity();
  return wall.radius_m;
}

double effectiveMass_kg(const ContactSide& a, const ContactSide& b) {
  if (a.infiniteMass && b.infiniteMass) return 0.0;
  if (a.infiniteMass) return b.mass_kg;
  if (b.infiniteMass) return a.mass_kg;
  return a.mass_kg * b.mass_kg / (a.mass_kg + b.mass_kg);
}

}  // namespace avatar
