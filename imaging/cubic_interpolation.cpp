#include "avatar/imaging/cubic_interpolation.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace avatar {

namespace {

// A separable 4 x 4 x 4 cubic interpolation of `image` at p and its gradient; weights(t, w, dw)
// gives a kernel's four weights and their derivatives at fractional offset t. Each of the 16
// rows along x is summed once.
template <class Weights>
double separableCubic(const Volume& image, const Eigen::Vector3d& p, Eigen::Vector3d& gradient,
                      const Weights& weights) {
  const Eigen::Vector3i base = p.array().floor().cast<int>();
  const Eigen::Vector3d f = p - base.cast<double>();
  double w[3][4], dw[3][4];
  int index[3][4];
  for (int a = 0; a < 3; ++a) {
    weights(f[a], w[a], dw[a]);
    for (int q = 0; q < 4; ++q) index[a][q] = std::clamp(base[a] - 1 + q, 0, image.dims[a] - 1);
  }
  double I = 0.0, dIx = 0.0, dIy = 0.0, dIz = 0.0;
  for (int c = 0; c < 4; ++c)
    for (int b2 = 0; b2 < 4; ++b2) {
      double row = 0.0, rowDx = 0.0;
      for (int a = 0; a < 4; ++a) {
        const double v = image.at(index[0][a], index[1][b2], index[2][c]);
        row += w[0][a] * v;
        rowDx += dw[0][a] * v;
      }
      const double wyz = w[1][b2] * w[2][c];
      I += wyz * row;
      dIx += wyz * rowDx;
      dIy += dw[1][b2] * w[2][c] * row;
      dIz += w[1][b2] * dw[2][c] * row;
    }
  gradient = Eigen::Vector3d(dIx, dIy, dIz);
  return I;
}

}  // namespace

// Trilinear interpolation of a blurred edge errs by ~0.08 voxel of distance between voxel
// centres, a pattern tied to the image grid that pulled fitted rotations back to where the
// shell points fall on voxel centres; Catmull-Rom is C1 and exact for quadratics.
double catmullRom(const Volume& image, const Eigen::Vector3d& p, Eigen::Vector3d& gradient) {
  return separableCubic(image, p, gradient, [](double t, double* w, double* dw) {
    const double t2 = t * t, t3 = t2 * t;
    w[0] = 0.5 * (-t3 + 2 * t2 - t), w[1] = 0.5 * (3 * t3 - 5 * t2 + 2);
    w[2] = 0.5 * (-3 * t3 + 4 * t2 + t), w[3] = 0.5 * (t3 - t2);
    dw[0] = 0.5 * (-3 * t2 + 4 * t - 1), dw[1] = 0.5 * (9 * t2 - 10 * t);
    dw[2] = 0.5 * (-9 * t2 + 8 * t + 1), dw[3] = 0.5 * (3 * t2 - 2 * t);
  });
}

Volume bSplineCoefficients(const Volume& image, Eigen::Vector3i lo, Eigen::Vector3i hi) {
  lo = lo.cwiseMax(0);
  hi = hi.cwiseMin(image.dims - Eigen::Vector3i::Ones());
  const Eigen::Vector3i n = (hi - lo + Eigen::Vector3i::Ones()).cwiseMax(1);
  Volume c(n, image.voxelSize_m);
  for (int k = 0; k < n.z(); ++k)
    for (int j = 0; j < n.y(); ++j)
      for (int i = 0; i < n.x(); ++i) c.at(i, j, k) = image.at(lo.x() + i, lo.y() + j, lo.z() + k);
  const double z = std::sqrt(3.0) - 2.0;
  // Each axis filters the lines along it in bundles of nx (one per x index, x innermost, so the
  // recursion walks contiguous rows): one line at a time along y and z, each value a stride away,
  // took a quarter of a D = 40 grain's tracking (7 of 28 ms). Per value the arithmetic is the same
  // as one line at a time. Along x the bundle is a single line.
  std::vector<double> lines;
  const std::size_t strideOf[3] = {1, std::size_t(n.x()), std::size_t(n.x()) * std::size_t(n.y())};
  for (int axis = 0; axis < 3; ++axis) {
    const int len = n[axis];
    if (len < 2) continue;
    const int width = axis == 0 ? 1 : n.x();  // lines per bundle
    // Bundles: along x one per (j, k); along y one per k; along z one per j. first: the linear
    // index of a bundle's first value, each line i further on by i, each step along it by step.
    const int bundles = axis == 0 ? n.y() * n.z() : (axis == 1 ? n.z() : n.y());
    const std::size_t step = strideOf[axis];
    auto first = [&](int bundle) {
      return axis == 1 ? std::size_t(bundle) * strideOf[2]
                       : std::size_t(bundle) * strideOf[1];  // x: (j, k) in order; z: j
    };
    lines.resize(std::size_t(len) * std::size_t(width));
    for (int bundle = 0; bundle < bundles; ++bundle) {
      float* values = c.values.data() + first(bundle);
      for (int t = 0; t < len; ++t)
        for (int i = 0; i < width; ++i)
          lines[std::size_t(t) * width + i] =
              6.0 * values[std::size_t(t) * step + i];  // gain (1 - z)(1 - 1/z)
      double* row0 = lines.data();
      // Causal pass, started from the mirrored sum (z^24 < 1e-13).
      double zk = z;
      for (int t = 1; t < std::min(len, 24); ++t, zk *= z) {
        const double* row = row0 + std::size_t(t) * width;
        for (int i = 0; i < width; ++i) row0[i] += zk * row[i];
      }
      for (int t = 1; t < len; ++t) {
        double* row = row0 + std::size_t(t) * width;
        const double* previous = row - width;
        for (int i = 0; i < width; ++i) row[i] += z * previous[i];
      }
      // Anti-causal pass.
      double* last = row0 + std::size_t(len - 1) * width;
      for (int i = 0; i < width; ++i) last[i] = z / (z * z - 1.0) * (last[i] + z * last[i - width]);
      for (int t = len - 2; t >= 0; --t) {
        double* row = row0 + std::size_t(t) * width;
        const double* next = row + width;
        for (int i = 0; i < width; ++i) row[i] = z * (next[i] - row[i]);
      }
      for (int t = 0; t < len; ++t)
        for (int i = 0; i < width; ++i)
          values[std::size_t(t) * step + i] = float(lines[std::size_t(t) * width + i]);
    }
  }
  return c;
}

double bSplineAt(const Volume& coefficients, const Eigen::Vector3d& p, Eigen::Vector3d& gradient) {
  return separableCubic(coefficients, p, gradient, [](double t, double* w, double* dw) {
    const double s = 1.0 - t, t2 = t * t;
    w[0] = s * s * s / 6.0, w[1] = (3 * t2 * t - 6 * t2 + 4) / 6.0;
    w[2] = (-3 * t2 * t + 3 * t2 + 3 * t + 1) / 6.0, w[3] = t2 * t / 6.0;
    dw[0] = -0.5 * s * s, dw[1] = 0.5 * (3 * t2 - 4 * t);
    dw[2] = 0.5 * (-3 * t2 + 2 * t + 1), dw[3] = 0.5 * t2;
  });
}

}  // namespace avatar
