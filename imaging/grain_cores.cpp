#include "avatar/imaging/grain_cores.h"

#include <algorithm>
#include <cmath>

#include <Eigen/QR>
#include <tbb/parallel_for.h>

namespace avatar {

namespace {
// A ball within this much of lying inside a larger one adds nothing (the distance map of a
// voxelised sphere has such balls all over its core).
constexpr float kContainedSlack_vox = 1.5f;
}  // namespace

std::vector<std::vector<CoreBall>> grainCores(const LabelField& labels, const std::vector<float>& d2,
                                              double coreFraction) {
  int32_t count = 0;
  for (int32_t l : labels.labels) count = std::max(count, l);
  std::vector<float> peak(static_cast<std::size_t>(count), 0.f);
  for (std::size_t s = 0; s < labels.labels.size(); ++s)
    if (const int32_t l = labels.labels[s]) peak[std::size_t(l) - 1] = std::max(peak[std::size_t(l) - 1], d2[s]);
  std::vector<std::vector<CoreBall>> candidates(static_cast<std::size_t>(count));
  const Eigen::Vector3i n = labels.dims;
  const float f2 = float(coreFraction * coreFraction);
  for (int k = 0; k < n.z(); ++k)
    for (int j = 0; j < n.y(); ++j)
      for (int i = 0; i < n.x(); ++i) {
        const std::size_t s = labels.linear(i, j, k);
        const int32_t l = labels.labels[s];
        if (l == 0 || d2[s] < f2 * peak[std::size_t(l) - 1]) continue;
        candidates[std::size_t(l) - 1].push_back({Eigen::Vector3f(float(i), float(j), float(k)), std::sqrt(d2[s])});
      }
  std::vector<std::vector<CoreBall>> cores(static_cast<std::size_t>(count));
  for (std::size_t l = 0; l < candidates.size(); ++l) {
    auto& c = candidates[l];
    std::stable_sort(c.begin(), c.end(), [](const CoreBall& a, const CoreBall& b) { return a.radius_vox > b.radius_vox; });
    for (const CoreBall& b : c) {
      bool covered = false;
      for (const CoreBall& kept : cores[l])
        if ((b.centre_vox - kept.centre_vox).norm() < 0.5f * kept.radius_vox ||
            (b.centre_vox - kept.centre_vox).norm() + b.radius_vox <= kept.radius_vox + kContainedSlack_vox) {
          covered = true;
          break;
        }
      if (!covered) cores[l].push_back(b);
    }
  }
  return cores;
}

void refineCoreBalls(std::vector<std::vector<CoreBall>>& cores, const Volume& image, const LabelField& labels,
                     float mid, float contrast) {
  const Eigen::Vector3i n = image.dims;
  tbb::parallel_for(std::size_t(0), cores.size(), [&](std::size_t l) {
    const int32_t label = int32_t(l) + 1;
    for (CoreBall& ball : cores[l]) {
      const int reach = int(std::ceil(ball.radius_vox + 1.5f));
      std::vector<Eigen::Vector3d> points;
      for (int dk = -reach; dk <= reach; ++dk)
        for (int dj = -reach; dj <= reach; ++dj)
          for (int di = -reach; di <= reach; ++di) {
            const int i = int(std::lround(ball.centre_vox.x())) + di, j = int(std::lround(ball.centre_vox.y())) + dj,
                      k = int(std::lround(ball.centre_vox.z())) + dk;
            if (i < 1 || j < 1 || k < 1 || i + 1 >= n.x() || j + 1 >= n.y() || k + 1 >= n.z()) continue;
            const float r = (Eigen::Vector3f(float(i), float(j), float(k)) - ball.centre_vox).norm();
            if (std::abs(r - ball.radius_vox) > 1.5f) continue;
            const float value = image.at(i, j, k);
            if (std::abs(value - mid) > 0.25f * std::abs(contrast)) continue;
            const int32_t own = labels.labels[labels.linear(i, j, k)];
            if (own != 0 && own != label) continue;
            bool nearOther = false;
            for (int q = -3; q <= 3 && !nearOther; ++q)
              for (int p = -3; p <= 3 && !nearOther; ++p)
                for (int o = -3; o <= 3 && !nearOther; ++o) {
                  const int a = std::clamp(i + o, 0, n.x() - 1), b = std::clamp(j + p, 0, n.y() - 1), c = std::clamp(k + q, 0, n.z() - 1);
                  const int32_t m = labels.labels[labels.linear(a, b, c)];
                  nearOther = m != 0 && m != label;
                }
            if (nearOther) continue;
            const Eigen::Vector3d g(0.5 * (image.at(i + 1, j, k) - image.at(i - 1, j, k)),
                                    0.5 * (image.at(i, j + 1, k) - image.at(i, j - 1, k)),
                                    0.5 * (image.at(i, j, k + 1) - image.at(i, j, k - 1)));
            const double g2 = g.squaredNorm();
            if (g2 < 1e-12) continue;
            points.push_back(Eigen::Vector3d(i, j, k) - (double(value) - mid) / g2 * g);
          }
      if (points.size() < 60) continue;
      // |p|^2 = 2 c.p + (r^2 - |c|^2): linear in (c, r^2 - |c|^2).
      Eigen::MatrixXd A(points.size(), 4);
      Eigen::VectorXd b(points.size());
      for (std::size_t q = 0; q < points.size(); ++q) {
        A.row(Eigen::Index(q)) << 2.0 * points[q].transpose(), 1.0;
        b[Eigen::Index(q)] = points[q].squaredNorm();
      }
      const Eigen::Vector4d x = A.colPivHouseholderQr().solve(b);
      const Eigen::Vector3d c = x.head<3>();
      const double r2 = x[3] + c.squaredNorm();
      if (!(r2 > 0.0)) continue;
      const double r = std::sqrt(r2);
      if ((c.cast<float>() - ball.centre_vox).norm() < 1.f && std::abs(float(r) - ball.radius_vox) < 1.5f) {
        ball.centre_vox = c.cast<float>();
        ball.radius_vox = float(r);
      }
    }
  });
}

}  // namespace avatar
