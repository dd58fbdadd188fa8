#include "avatar/imaging/contact_splits.h"

#include "avatar/imaging/neck_fit.h"

#include <tbb/parallel_for.h>
#include <Eigen/Eigenvalues>
#include <Eigen/QR>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>

namespace avatar {

namespace {

struct Interface {
  std::size_t faces = 0;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
};

LocalSurface fitPlane(const std::vector<Eigen::Vector3d>& points) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p;
  mean /= double(points.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : points) cov += (p - mean) * (p - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  LocalSurface plane;
  plane.sphere = false;
  plane.point = mean;
  plane.normal = eig.eigenvectors().col(0);
  return plane;
}

// Algebraic least squares (|p|^2 = 2 c.p + r^2 - |c|^2); a plane when the points are too flat.
LocalSurface fitSphere(const std::vector<Eigen::Vector3d>& points) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p;
  mean /= double(points.size());
  Eigen::MatrixXd A(points.size(), 4);
  Eigen::VectorXd b(points.size());
  for (std::size_t q = 0; q < points.size(); ++q) {
    const Eigen::Vector3d p = points[q] - mean;
    A.row(Eigen::Index(q)) << 2.0 * p.transpose(), 1.0;
    b[Eigen::Index(q)] = p.squaredNorm();
  }
  const Eigen::Vector4d x = A.colPivHouseholderQr().solve(b);
  const double r2 = x[3] + x.head<3>().squaredNorm();
  if (!(r2 > 0.0) || !std::isfinite(r2)) return fitPlane(points);
  LocalSurface sphere;
  sphere.point = mean + x.head<3>();
  sphere.radius = std::sqrt(r2);
  return sphere;
}

// A model fitted to its inliers (within kInlier_vox), three rounds from all points: edge points
// near a neck mix the surface with a rim or the other grain's skin.
constexpr double kInlier_vox = 0.3;
std::size_t countInliers(const LocalSurface& model, const std::vector<Eigen::Vector3d>& points) {
  std::size_t n = 0;
  for (const auto& p : points) n += std::abs(model.distance(p)) < kInlier_vox;
  return n;
}
LocalSurface fitTrimmed(const std::vector<Eigen::Vector3d>& points, bool sphere,
                        std::size_t& inliers) {
  std::vector<Eigen::Vector3d> use = points;
  LocalSurface model;
  for (int round = 0; round < 4; ++round) {
    model = sphere ? fitSphere(use) : fitPlane(use);
    std::vector<Eigen::Vector3d> keep;
    for (const auto& p : points)
      if (std::abs(model.distance(p)) < (round < 2 ? 3.0 - round : kInlier_vox)) keep.push_back(p);
    if (keep.size() < 12) break;
    use = std::move(keep);
  }
  inliers = countInliers(model, points);
  return model;
}

// The sphere with the most inliers among those through 4 random points (RANSAC, seeded: the
// same points give the same sphere), refitted to its inliers. Why: a cup's ring mixes the dimple
// with its rim and the body's outer surface; least squares from all points, even trimmed,
// settles between them (a D = 20 dimple of radius 20 came out r 14.7 or a plane, with a fifth
// of its points within 0.3 voxel). CGAL and Eigen offer no robust sphere fit for points.
LocalSurface fitSphereConsensus(const std::vector<Eigen::Vector3d>& points, std::size_t& inliers) {
  LocalSurface best;
  inliers = 0;
  if (points.size() < 4) return best;
  std::mt19937 rng(uint32_t(points.size()));
  std::uniform_int_distribution<std::size_t> pick(0, points.size() - 1);
  std::vector<Eigen::Vector3d> four(4);  // one allocation for all trials
  for (int trial = 0; trial < 300; ++trial) {
    for (Eigen::Vector3d& p : four) p = points[pick(rng)];
    const LocalSurface s = fitSphere(four);
    if (!s.sphere || !(s.radius > 1.0) || s.radius > 1e3) continue;
    const std::size_t count = countInliers(s, points);
    if (count > inliers) inliers = count, best = s;
  }
  if (inliers < 12) return best;
  std::vector<Eigen::Vector3d> use;
  for (const auto& p : points)
    if (std::abs(best.distance(p)) < kInlier_vox) use.push_back(p);
  const LocalSurface refined = fitSphere(use);
  const std::size_t count = countInliers(refined, points);
  if (refined.sphere && count >= inliers) inliers = count, best = refined;
  return best;
}

// Sphere or plane, whichever explains more edge points (a sphere must explain a fifth more: a
// ring of a plane also lies on a sphere through it).
LocalSurface fitSurface(const std::vector<Eigen::Vector3d>& points) {
  std::size_t planeInliers = 0, sphereInliers = 0, consensusInliers = 0;
  const LocalSurface plane = fitTrimmed(points, false, planeInliers);
  LocalSurface sphere = fitTrimmed(points, true, sphereInliers);
  // Only where neither trimmed fit explains half the points (a mixed ring): the consensus costs
  // 300 passes over the points, 46 s of a 512^3 pipeline's 10 minutes when run for every ring.
  if (2 * std::max(planeInliers, sphereInliers) < points.size()) {
    const LocalSurface consensus = fitSphereConsensus(points, consensusInliers);
    if (consensus.sphere && consensusInliers > sphereInliers) sphere = consensus, sphereInliers = consensusInliers;
  }
  return (sphere.sphere && double(sphereInliers) > 1.2 * double(planeInliers)) ? sphere : plane;
}

}  // namespace

std::vector<ContactSplit> contactSplits(const Volume& image, const LabelField& labels,
                                        const PhaseModel& phases, const std::vector<float>* grainMeans) {
  const Eigen::Vector3i n = labels.dims;
  std::map<std::pair<int32_t, int32_t>, Interface> interfaces;
  for (int k = 0; k < n.z(); ++k)
    for (int j = 0; j < n.y(); ++j)
      for (int i = 0; i < n.x(); ++i) {
        const int32_t a = labels.labels[labels.linear(i, j, k)];
        if (a == 0) continue;
        const int step[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
        for (const auto& s : step) {
          const int I = i + s[0], J = j + s[1], K = k + s[2];
          if (I >= n.x() || J >= n.y() || K >= n.z()) continue;
          const int32_t b = labels.labels[labels.linear(I, J, K)];
          if (b == 0 || b == a) continue;
          Interface& f = interfaces[{std::min(a, b), std::max(a, b)}];
          ++f.faces;
          f.sum += Eigen::Vector3d(i + 0.5 * s[0], j + 0.5 * s[1], k + 0.5 * s[2]);
        }
      }
  std::vector<ContactSplit> pairs;
  for (const auto& [key, f] : interfaces) {
    ContactSplit c;
    c.first = key.first;
    c.second = key.second;
    c.neckCentre_vox = f.sum / double(f.faces);
    c.neckRadius_vox = std::sqrt(double(f.faces) / M_PI);
    pairs.push_back(c);
  }
  std::vector<uint8_t> ok(pairs.size(), 0);
  tbb::parallel_for(std::size_t(0), pairs.size(), [&](std::size_t p) {
    ContactSplit& c = pairs[p];
    // Each side's edge at its own mid grey (a bright grain beside a dim one: one mid grey for
    // both puts the bright one's edge points outside its surface and the split into the dim one).
    float mid[2], contrast[2], mean[2];
    for (int side = 0; side < 2; ++side) {
      const std::size_t label = std::size_t(side == 0 ? c.first : c.second);
      const PhaseModel own =
          grainMeans && label <= grainMeans->size() ? phases.withGrainMean((*grainMeans)[label - 1]) : phases;
      mid[side] = own.threshold();
      mean[side] = own.grainMean;
      contrast[side] = std::abs(own.grainMean - own.voidMean);
    }
    // The ring where the gap is open, and (for a grain with too few edge points facing the other
    // on it: a ball nested in a cup, whose contact spreads over most of its underside) a wider
    // ball whose whole free surface, in any direction, is fitted instead.
    const double inner = c.neckRadius_vox + 1.5, outer = c.neckRadius_vox + 6.0,
                 wide = c.neckRadius_vox + 12.0;
    const int reach = int(std::ceil(wide)) + 1;
    std::vector<Eigen::Vector3d> points[2], outward[2], anywhere[2];
    std::vector<Eigen::Vector3d> ownVoxels[2];
    const Eigen::Vector3i centre = c.neckCentre_vox.array().round().cast<int>();
    for (int dk = -reach; dk <= reach; ++dk)
      for (int dj = -reach; dj <= reach; ++dj)
        for (int di = -reach; di <= reach; ++di) {
          const int i = centre.x() + di, j = centre.y() + dj, k = centre.z() + dk;
          if (i < 2 || j < 2 || k < 2 || i + 2 >= n.x() || j + 2 >= n.y() || k + 2 >= n.z())
            continue;
          const Eigen::Vector3d x(i, j, k);
          const double r = (x - c.neckCentre_vox).norm();
          if (r > wide) continue;
          const int32_t l = labels.labels[labels.linear(i, j, k)];
          for (int side = 0; side < 2; ++side)
            if (l == (side == 0 ? c.first : c.second) && r <= outer) ownVoxels[side].push_back(x);
          if (r < inner) continue;
          const float value = image.at(i, j, k);
          if (std::abs(value - mid[0]) > 0.3f * contrast[0] && std::abs(value - mid[1]) > 0.3f * contrast[1])
            continue;
          // Which grain this edge voxel belongs to: the label nearest to it (within 3 voxels),
          // unless the two grains are equally near.
          int32_t owner = 0;
          int nearest[2] = {1 << 30, 1 << 30};
          for (int q = -3; q <= 3; ++q)
            for (int pp = -3; pp <= 3; ++pp)
              for (int o = -3; o <= 3; ++o) {
                const int I = std::clamp(i + o, 0, n.x() - 1), J = std::clamp(j + pp, 0, n.y() - 1),
                          K = std::clamp(k + q, 0, n.z() - 1);
                const int32_t m = labels.labels[labels.linear(I, J, K)];
                const int d2 = o * o + pp * pp + q * q;
                if (m == c.first) nearest[0] = std::min(nearest[0], d2);
                if (m == c.second) nearest[1] = std::min(nearest[1], d2);
              }
          if (nearest[0] < nearest[1])
            owner = c.first;
          else if (nearest[1] < nearest[0])
            owner = c.second;
          if (owner == 0) continue;
          const int side = owner == c.first ? 0 : 1;
          if (std::abs(value - mid[side]) > 0.3f * contrast[side]) continue;
          const Eigen::Vector3d g(0.5 * (image.at(i + 1, j, k) - image.at(i - 1, j, k)),
                                  0.5 * (image.at(i, j + 1, k) - image.at(i, j - 1, k)),
                                  0.5 * (image.at(i, j, k + 1) - image.at(i, j, k - 1)));
          if (g.squaredNorm() < 1e-12) continue;
          const Eigen::Vector3d onEdge = x - (double(value) - mid[side]) / g.squaredNorm() * g;
          anywhere[side].push_back(onEdge);
          if (r > outer) continue;
          points[side].push_back(onEdge);
          outward[side].push_back(-g.normalized() *
                                  (phases.grainMean > phases.voidMean ? 1.0 : -1.0));
        }
    // Only the faces that look at each other: a plate's far side lies within the ring too. A
    // grain with few of them on the ring is a ball nested in a cup: most of its underside is
    // neck. Measured on the accuracy trials: a D = 20 ball in a cup has 0.02-0.14 facing edge
    // points per voxel^2 of the ring's (flat) area, every other contact (D = 20 and 40,
    // convex-convex, -flat, -concave) 0.9-2.2; fitted on its few (12-80) the ball came out of
    // radius 10.7-11.8 for 10, or a plane, and the split cut 11 % off it in 1 trial in 8 (its
    // contact normal erred by 1.2 degrees on average there).
    constexpr double kMinFacingPerRingArea = 0.5;
    const double ringArea = M_PI * (outer * outer - inner * inner);
    if (ownVoxels[0].empty() || ownVoxels[1].empty()) return;
    Eigen::Vector3d towards = Eigen::Vector3d::Zero();
    for (const auto& v : ownVoxels[1]) towards += v / double(ownVoxels[1].size());
    for (const auto& v : ownVoxels[0]) towards -= v / double(ownVoxels[0].size());
    towards.normalize();
    for (int side = 0; side < 2; ++side) {
      std::vector<Eigen::Vector3d> facing;
      for (std::size_t q = 0; q < points[side].size(); ++q)
        if (outward[side][q].dot(side == 0 ? towards : -towards) > 0.3)
          facing.push_back(points[side][q]);
      const bool enough =
          facing.size() >= 12 && double(facing.size()) >= kMinFacingPerRingArea * ringArea;
      points[side] = enough ? std::move(facing) : std::move(anywhere[side]);
    }
    if (points[0].size() < 12 || points[1].size() < 12) return;
    LocalSurface* surface[2] = {&c.firstSurface, &c.secondSurface};
    for (int side = 0; side < 2; ++side) *surface[side] = fitSurface(points[side]);
    // The watershed boundary through a neck is rough: some edge points near it carry the wrong
    // label. Reassign every point to the surface it lies nearer, and refit.
    std::vector<Eigen::Vector3d> all = points[0];
    all.insert(all.end(), points[1].begin(), points[1].end());
    for (int round = 0; round < 3; ++round) {
      std::vector<Eigen::Vector3d> mine[2];
      for (const auto& q : all)
        mine[std::abs(surface[0]->distance(q)) <= std::abs(surface[1]->distance(q)) ? 0 : 1]
            .push_back(q);
      if (mine[0].size() < 12 || mine[1].size() < 12) break;
      for (int side = 0; side < 2; ++side) *surface[side] = fitSurface(mine[side]);
    }
    for (int side = 0; side < 2; ++side) {
      // Orient: the grain's own voxels near the neck lie inside its surface.
      int negative = 0, positive = 0;
      for (const auto& v : ownVoxels[side])
        (surface[side]->distance(v) < 0.0 ? negative : positive)++;
      if (positive > negative) {
        if (surface[side]->sphere)
          surface[side]->orientation = -1.0;
        else
          surface[side]->normal = -surface[side]->normal;
      }
    }
    if (const auto neck =
            fitNeck(image, labels, c, mean[0], mean[1], phases.voidMean, phases.edgeBlur_vox)) {
      c.neckFitted = true;
      c.neckFirst = neck->first;
      c.neckSecond = neck->second;
    }
    ok[p] = 1;
  });
  std::vector<ContactSplit> out;
  for (std::size_t p = 0; p < pairs.size(); ++p)
    if (ok[p]) out.push_back(pairs[p]);
  return out;
}

}  // namespace avatar
