#include "avatar/vdb/avatar_builders.h"

#include "../test_helpers.h"

#include <catch2/catch.hpp>

#include <Eigen/Geometry>

using namespace avatar;

namespace {
double relErr(double a, double b) { return std::abs(a / b - 1.0); }

DenseSdf sphereDense(double r, double off) {
  const int half = int(r) + 6;
  DenseSdf d(Eigen::Vector3i::Constant(-half), Eigen::Vector3i::Constant(2 * half + 1), 0.f);
  for (int k = -half; k <= half; ++k)
    for (int j = -half; j <= half; ++j)
      for (int i = -half; i <= half; ++i)
        d.at(i, j, k) = float(std::sqrt((i - off) * (i - off) + (j - 0.7 * off) * (j - 0.7 * off) + k * k) - r);
  return d;
}
}  // namespace

TEST_CASE("sphere volume, centroid and inertia match the closed forms", "[vdb]") {
  // Target: 0.5 %. The curvature-corrected Heaviside does ~0.01 %; 0.1 % leaves room for the
  // 1/256-voxel storage of the field.
  const AvatarPtr a = makeSphereAvatar(23.0);
  const double r = 11.5, V = 4.0 / 3.0 * M_PI * r * r * r, I = 0.4 * V * r * r;
  const MassProperties& mp = a->massProperties();
  CHECK(relErr(mp.volume_vox3, V) < 1e-3);
  for (int i = 0; i < 3; ++i) CHECK(relErr(mp.principalMoments_vox5[i], I) < 1e-3);
  CHECK(mp.centroid_vox.norm() < 1e-6);
  // SI scaling: mass = rho V dx^3, inertia = rho I dx^5.
  const double dx = a->voxelSize_m(), rho = a->material().density_kg_m3;
  CHECK(relErr(a->mass_kg(), rho * V * dx * dx * dx) < 1e-3);
  CHECK(relErr(a->principalInertia_kgm2()[0], rho * I * std::pow(dx, 5)) < 1e-3);
}

TEST_CASE("volume error of the plain smoothed Heaviside converges at second order", "[vdb]") {
  // Without the curvature correction the bias is k eps^2 * area * mean curvature, i.e. a relative
  // error ~ 1/D^2: halving the voxel size must divide it by about 4 (at least 3 here).
  HeavisideOptions plain;
  plain.halfWidth_vox = 1.5;
  plain.curvatureCorrection = false;
  double err[2];
  for (int level = 0; level < 2; ++level) {
    const double r = 6.0 * (1 << level);
    const double V = 4.0 / 3.0 * M_PI * r * r * r;
    err[level] = computeMassProperties(sphereDense(r, 0.37), plain).volume_vox3 / V - 1.0;
  }
  CHECK(err[0] > 0.0);
  CHECK(err[0] / err[1] > 3.0);
  CHECK(err[0] / err[1] < 5.0);
  // With the correction the error at the coarse level is already below 0.1 %.
  const double r = 6.0, V = 4.0 / 3.0 * M_PI * r * r * r;
  CHECK(relErr(computeMassProperties(sphereDense(r, 0.37)).volume_vox3, V) < 1e-3);
}

TEST_CASE("ellipsoid mass properties and principal axes", "[vdb]") {
  const Eigen::Vector3d ax(14.0, 10.0, 7.0);
  const double V = 4.0 / 3.0 * M_PI * ax.prod();
  const Eigen::Vector3d I = V / 5.0 *
      Eigen::Vector3d(ax.y() * ax.y() + ax.z() * ax.z(), ax.x() * ax.x() + ax.z() * ax.z(),
                      ax.x() * ax.x() + ax.y() * ax.y());
  const AvatarPtr a = makeEllipsoidAvatar(ax);
  CHECK(relErr(a->volume_vox3(), V) < 5e-3);
  for (int i = 0; i < 3; ++i) CHECK(relErr(a->massProperties().principalMoments_vox5[i], I[i]) < 5e-3);

  SECTION("a rotated, shifted ellipsoid mesh is brought into its principal frame") {
    const Eigen::Matrix3d R =
        Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    const Eigen::Vector3d shift(3.3, -1.2, 0.4);
    TriangleMesh mesh = starShapedMesh(
        [&](const Eigen::Vector3d& u) { return 1.0 / std::sqrt(u.cwiseQuotient(ax).squaredNorm()); }, 60);
    for (Eigen::Vector3d& v : mesh.vertices) v = R * v + shift;
    FramePose pose;
    const AvatarPtr b = makeMeshAvatar(mesh, AvatarOptions(), &pose);
    for (int i = 0; i < 3; ++i) {
      // Axes are defined up to sign.
      const double ang = test::angleDeg(pose.axes.col(i), R.col(i));
      CHECK(std::min(ang, 180.0 - ang) < 0.5);
    }
    CHECK((pose.centroid_vox - shift).norm() < 0.05);
    CHECK(relErr(b->volume_vox3(), V) < 5e-3);
    // In its own frame the inertia tensor is diagonal.
    const Eigen::Matrix3d J = b->massProperties().inertia_vox5;
    CHECK(std::abs(J(0, 1)) + std::abs(J(0, 2)) + std::abs(J(1, 2)) < 1e-3 * J.trace());
  }
}

TEST_CASE(
    "turning radius: a sphere's bounding radius, a prolate ellipsoid's a sqrt(2 b^2 / (a^2 + b^2))",
    "[vdb]") {
  // A force at surface point p along n turns the grain at I^-1 (p x n). For a solid prolate
  // ellipsoid (semi-axes a > b = c) the largest (p x n)^T I^-1 (p x n) is at the tip, across the
  // long axis: a^2 / I_b with I_b = V (a^2 + b^2) / 5, and I_min = V 2 b^2 / 5 (about the long
  // axis), so r^2 = I_min a^2 / I_b = a^2 2 b^2 / (a^2 + b^2). The avatar's is widened by
  // boundingRadius / nodeExtent (the surface beyond the nodes).
  const AvatarPtr sphere = makeSphereAvatar(20.0);
  CHECK(sphere->turningRadius_vox() == sphere->boundingRadius_vox());
  const double a = 20.0, b = 8.0;
  const AvatarPtr prolate = makeEllipsoidAvatar(Eigen::Vector3d(a, b, b));
  const double onNodes =
      prolate->turningRadius_vox() * prolate->nodeExtent_vox() / prolate->boundingRadius_vox();
  CHECK(onNodes == Approx(a * std::sqrt(2.0 * b * b / (a * a + b * b))).epsilon(0.02));
  // Half the bounding radius: the rotational step bound 1.9 times longer than the bounding
  // radius gave.
  CHECK(prolate->turningRadius_vox() < 0.55 * prolate->boundingRadius_vox());
  // A triaxial ellipsoid lies between: never beyond the bounding radius.
  const AvatarPtr triaxial = makeEllipsoidAvatar(Eigen::Vector3d(14, 10, 7));
  CHECK(triaxial->turningRadius_vox() < triaxial->boundingRadius_vox());
  CHECK(triaxial->turningRadius_vox() > 0.5 * triaxial->boundingRadius_vox());
}

TEST_CASE("superquadric volume and inertia match the closed forms", "[vdb]") {
  const Eigen::Vector3d ax(13.0, 10.0, 8.0);
  for (const auto& e : {std::pair<double, double>(1.0, 1.0), {0.6, 0.8}, {0.8, 0.6}}) {
    const AvatarPtr a = makeSuperquadricAvatar(ax, e.first, e.second);
    const double V = superquadricVolume(ax, e.first, e.second);
    Eigen::Vector3d I = superquadricMoments(ax, e.first, e.second);
    std::sort(I.data(), I.data() + 3);
    INFO("e1 = " << e.first << ", e2 = " << e.second);
    CHECK(relErr(a->volume_vox3(), V) < 5e-3);
    for (int i = 0; i < 3; ++i) CHECK(relErr(a->massProperties().principalMoments_vox5[i], I[i]) < 5e-3);
  }
}

TEST_CASE("bad material values are refused with the field named", "[vdb]") {
  AvatarOptions o;
  o.material.voxelSize_m = 0.0;
  CHECK_THROWS_WITH(makeSphereAvatar(10.0, o), Catch::Contains("voxel_size_m"));
  o.material.voxelSize_m = 1e-5;
  o.material.density_kg_m3 = -1.0;
  CHECK_THROWS_WITH(makeSphereAvatar(10.0, o), Catch::Contains("density_kg_m3"));
  CHECK_THROWS_WITH(makeSphereAvatar(-3.0), Catch::Contains("diameter"));
}
