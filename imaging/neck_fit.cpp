#include "avatar/imaging/neck_fit.h"

#include "avatar/imaging/least_squares_functor.h"

#include <Eigen/Geometry>
#include <unsupported/Eigen/NonLinearOptimization>

#include <algorithm>
#include <cmath>
#include <vector>

namespace avatar {

namespace {

// One local surface's parameters: a sphere's centre and radius (4), or a plane's tilt in two
// tangent directions of its ring-fitted normal and its offset (3: a plane's normal has two
// degrees of freedom, and a free 3-vector would leave the least squares singular).
struct SurfaceModel {
  LocalSurface start;
  Eigen::Vector3d t1 = Eigen::Vector3d::UnitX(), t2 = Eigen::Vector3d::UnitY();
  explicit SurfaceModel(const LocalSurface& s) : start(s) {
    if (!s.sphere) {
      t1 = s.normal.unitOrthogonal();
      t2 = s.normal.cross(t1);
    }
  }
  int size() const { return start.sphere ? 4 : 3; }
  void initial(double* p) const {
    if (start.sphere) {
      p[0] = start.point.x(), p[1] = start.point.y(), p[2] = start.point.z(), p[3] = start.radius;
    } else {
      p[0] = p[1] = p[2] = 0.0;
    }
  }
  LocalSurface surface(const double* p) const {
    LocalSurface s = start;
    if (start.sphere) {
      s.point = Eigen::Vector3d(p[0], p[1], p[2]);
      s.radius = p[3];
    } else {
      s.normal = (start.normal + p[0] * t1 + p[1] * t2).normalized();
      s.point = start.point + p[2] * s.normal;
    }
    return s;
  }
  /// Signed distance at x and its derivatives by the parameters.
  double distance(const double* p, const Eigen::Vector3d& x, double* dd) const {
    if (start.sphere) {
      const Eigen::Vector3d r = x - Eigen::Vector3d(p[0], p[1], p[2]);
      const double n = std::max(r.norm(), 1e-9);
      const double o = start.orientation;
      for (int a = 0; a < 3; ++a) dd[a] = -o * r[a] / n;
      dd[3] = -o;
      return o * (n - p[3]);
    }
    const Eigen::Vector3d m = start.normal + p[0] * t1 + p[1] * t2;
    const double len = m.norm();
    const Eigen::Vector3d n = m / len, rel = x - start.point;
    // d = n . (x - p0) - offset; dn/d(alpha) = (t - n (n . t)) / |m|.
    dd[0] = (t1 - n * n.dot(t1)).dot(rel) / len;
    dd[1] = (t2 - n * n.dot(t2)).dot(rel) / len;
    dd[2] = -1.0;
    return n.dot(rel) - p[2];
  }
};

double normalCdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }
double normalPdf(double z) { return std::exp(-0.5 * z * z) / std::sqrt(2.0 * M_PI); }

// Residuals sqrt(w) (model - I) over the voxels, with the analytic Jacobian, for Eigen's
// Levenberg-Marquardt; parameters: surface a, surface b, then v, C_a, C_b, s.
struct NeckFunctor : DynamicLeastSquaresFunctor {
  const SurfaceModel* a;
  const SurfaceModel* b;
  const std::vector<Eigen::Vector3d>* points;
  const std::vector<double>* intensity;
  const std::vector<double>* weight;  ///< sqrt of the robust weights

  int inputs() const { return a->size() + b->size() + 4; }
  int values() const { return int(points->size()); }

  double residual(const Eigen::VectorXd& x, std::size_t q, double* row) const {
    const int na = a->size(), nb = b->size(), s = na + nb;
    double da[4], db[4];
    const double dA = a->distance(x.data(), (*points)[q], da);
    const double dB = b->distance(x.data() + na, (*points)[q], db);
    const double sigma = x[s + 3];
    const double zA = -dA / sigma, zB = -dB / sigma;
    const double model = x[s] + x[s + 1] * normalCdf(zA) + x[s + 2] * normalCdf(zB);
    const double w = (*weight)[q];
    if (row) {
      const double gA = x[s + 1] * normalPdf(zA), gB = x[s + 2] * normalPdf(zB);
      for (int k = 0; k < na; ++k) row[k] = -w * gA * da[k] / sigma;
      for (int k = 0; k < nb; ++k) row[na + k] = -w * gB * db[k] / sigma;
      row[s] = w;
      row[s + 1] = w * normalCdf(zA);
      row[s + 2] = w * normalCdf(zB);
      row[s + 3] = w * (gA * dA + gB * dB) / (sigma * sigma);
    }
    return w * (model - (*intensity)[q]);
  }
  int operator()(const Eigen::VectorXd& x, Eigen::VectorXd& f) const {
    for (std::size_t q = 0; q < points->size(); ++q) f[Eigen::Index(q)] = residual(x, q, nullptr);
    return 0;
  }
  int df(const Eigen::VectorXd& x, Eigen::MatrixXd& jac) const {
    std::vector<double> row(static_cast<std::size_t>(inputs()));
    for (std::size_t q = 0; q < points->size(); ++q) {
      residual(x, q, row.data());
      for (int k = 0; k < inputs(); ++k) jac(Eigen::Index(q), k) = row[std::size_t(k)];
    }
    return 0;
  }
};

// The fit may change a surface's curvature much (an irregular grain's ring and neck lie on no
// one sphere: radii of 15 came out 20-30) while moving it little where it matters; judged there.
// Measured on the 512^3 pipeline's irregular grains: a limit on the centre's move (3 voxels)
// and radius (a third) kept 539 of 6217 pairs.
bool plausible(const LocalSurface& fitted, const LocalSurface& ring, const Eigen::Vector3d& neck) {
  if (fitted.sphere && !(fitted.radius > 1.0 && std::isfinite(fitted.radius))) return false;
  const double moved = std::abs(fitted.distance(neck) - ring.distance(neck));
  const double h = 1e-3;
  Eigen::Vector3d gf, gr;
  for (int a = 0; a < 3; ++a) {
    const Eigen::Vector3d e = h * Eigen::Vector3d::Unit(a);
    gf[a] = fitted.distance(neck + e) - fitted.distance(neck - e);
    gr[a] = ring.distance(neck + e) - ring.distance(neck - e);
  }
  return moved < 1.0 && gf.normalized().dot(gr.normalized()) > std::cos(20.0 * M_PI / 180.0);
}

}  // namespace

std::optional<NeckFit> fitNeck(const Volume& image, const LabelField& labels,
                               const ContactSplit& split, float firstMean, float secondMean,
                               float voidMean, double blur_vox, const NeckFitOptions& options) {
  if (!(blur_vox > 0.0)) return std::nullopt;
  const SurfaceModel a(split.firstSurface), b(split.secondSurface);
  // The voxels of the pair (or void) within the neck, near either ring-fitted surface: farther
  // than 2 blurs plus half a voxel from both the image is flat and tells nothing.
  const double radius = split.neckRadius_vox + options.pad_vox;
  const double near = 2.0 * blur_vox + 0.5;
  const Eigen::Vector3i lo = (split.neckCentre_vox.array() - radius).floor().cast<int>().max(1);
  const Eigen::Vector3i hi =
      (split.neckCentre_vox.array() + radius).ceil().cast<int>().min(image.dims.array() - 2);
  std::vector<Eigen::Vector3d> points;
  std::vector<double> intensity;
  for (int k = lo.z(); k <= hi.z(); ++k)
    for (int j = lo.y(); j <= hi.y(); ++j)
      for (int i = lo.x(); i <= hi.x(); ++i) {
        const Eigen::Vector3d x(i, j, k);
        if ((x - split.neckCentre_vox).norm() > radius) continue;
        const int32_t l = labels.labels[labels.linear(i, j, k)];
        if (l != 0 && l != split.first && l != split.second) continue;
        const double dA = split.firstSurface.distance(x), dB = split.secondSurface.distance(x);
        if (std::min(std::abs(dA), std::abs(dB)) > near || std::min(dA, dB) < -near) continue;
        points.push_back(x);
        intensity.push_back(image.at(i, j, k));
      }
  if (points.size() > options.maxVoxels) {
    const std::size_t stride = (points.size() + options.maxVoxels - 1) / options.maxVoxels;
    std::size_t kept = 0;
    for (std::size_t q = 0; q < points.size(); q += stride, ++kept) {
      points[kept] = points[q];
      intensity[kept] = intensity[q];
    }
    points.resize(kept);
    intensity.resize(kept);
  }
  if (points.size() < 50) return std::nullopt;
  const int na = a.size(), nb = b.size(), s = na + nb;
  Eigen::VectorXd x(s + 4);
  a.initial(x.data());
  b.initial(x.data() + na);
  x[s] = voidMean;
  x[s + 1] = firstMean - voidMean;
  x[s + 2] = secondMean - voidMean;
  x[s + 3] = blur_vox;
  const double contrast = std::max(std::abs(double(firstMean - voidMean)), 1e-12);
  std::vector<double> weight(points.size(), 1.0);
  NeckFunctor functor{{}, &a, &b, &points, &intensity, &weight};
  Eigen::VectorXd f(points.size());
  for (int round = 0; round < options.rounds; ++round) {
    // Cauchy weights at 3 robust deviations of the residuals (at least half a percent of the
    // contrast): a cup's rim or a third grain's skin within the neck's ball is another surface
    // than the model's, and least squares would bend the model towards it.
    std::fill(weight.begin(), weight.end(), 1.0);
    functor(x, f);
    std::vector<double> absolute(points.size());
    for (std::size_t q = 0; q < points.size(); ++q) absolute[q] = std::abs(f[Eigen::Index(q)]);
    std::nth_element(absolute.begin(), absolute.begin() + long(absolute.size() / 2),
                     absolute.end());
    const double scale = std::max(3.0 * 1.4826 * absolute[absolute.size() / 2], 0.005 * contrast);
    for (std::size_t q = 0; q < points.size(); ++q) {
      const double r = f[Eigen::Index(q)] / scale;
      weight[q] = 1.0 / std::sqrt(1.0 + r * r);
    }
    Eigen::LevenbergMarquardt<NeckFunctor> lm(functor);
    lm.parameters.maxfev = 40;
    lm.parameters.xtol = 1e-8;
    lm.parameters.ftol = 1e-10;
    lm.minimize(x);
  }
  NeckFit fit;
  fit.first = a.surface(x.data());
  fit.second = b.surface(x.data() + na);
  fit.blur_vox = x[s + 3];
  // The model's edges are blurred half-spaces; a blurred ball (of grain or of void, a cup's) has
  // its mid grey sigma^2 / R inside its surface (grain_level_set.h). The centres are unaffected.
  for (LocalSurface* surface : {&fit.first, &fit.second})
    if (surface->sphere) surface->radius += fit.blur_vox * fit.blur_vox / surface->radius;
  fit.voxels = points.size();
  std::fill(weight.begin(), weight.end(), 1.0);
  functor(x, f);
  fit.rms = std::sqrt(f.squaredNorm() / double(points.size())) / contrast;
  // A blur far from the image's own says the model does not hold (irregular surfaces, a third
  // grain): the fits that went astray on the pipeline's grains needed 1.2-1.6 for 1.05.
  const bool blurHolds = std::abs(fit.blur_vox / blur_vox - 1.0) < 0.2;
  if (!x.allFinite() || !blurHolds ||
      !plausible(fit.first, split.firstSurface, split.neckCentre_vox) ||
      !plausible(fit.second, split.secondSurface, split.neckCentre_vox))
    return std::nullopt;
  return fit;
}

std::optional<SurfaceContact> closestApproach(const LocalSurface& first, const LocalSurface& second,
                                              const Eigen::Vector3d& near_vox) {
  SurfaceContact c;
  Eigen::Vector3d p1, p2;
  if (first.sphere && second.sphere) {
    if (first.orientation < 0.0 && second.orientation < 0.0) return std::nullopt;
    const Eigen::Vector3d axis = second.point - first.point;
    if (!(axis.norm() > 0.0)) return std::nullopt;
    const Eigen::Vector3d u = axis.normalized();
    if (first.orientation > 0.0 && second.orientation > 0.0) {
      p1 = first.point + first.radius * u;
      p2 = second.point - second.radius * u;
      c.normal = u;
      c.gap_vox = axis.norm() - first.radius - second.radius;
    } else if (first.orientation > 0.0) {
      // A ball (first) in a cup: it touches the cup's wall on the side away from the cup's centre.
      p1 = first.point - first.radius * u;
      p2 = second.point - second.radius * u;
      c.normal = -u;
      c.gap_vox = second.radius - first.radius - axis.norm();
    } else {
      // A cup (first) holding a ball: the cup's outward normal there points to its centre.
      p2 = second.point + second.radius * u;
      p1 = first.point + first.radius * u;
      c.normal = -u;
      c.gap_vox = first.radius - second.radius - axis.norm();
    }
  } else if (first.sphere != second.sphere) {
    const LocalSurface& ball = first.sphere ? first : second;
    const LocalSurface& plane = first.sphere ? second : first;
    if (ball.orientation < 0.0) return std::nullopt;
    const double height = plane.normal.dot(ball.point - plane.point);
    const Eigen::Vector3d onPlane = ball.point - height * plane.normal;
    const Eigen::Vector3d onBall = ball.point - ball.radius * plane.normal;
    p1 = first.sphere ? onBall : onPlane;
    p2 = first.sphere ? onPlane : onBall;
    c.normal = first.sphere ? Eigen::Vector3d(-plane.normal) : plane.normal;
    c.gap_vox = height - ball.radius;
  } else {
    // Two planes: the split's normal, at the point of the split nearest to the neck.
    c.normal = (first.normal - second.normal).normalized();
    const double d1 = first.distance(near_vox), d2 = second.distance(near_vox);
    p1 = near_vox - d1 * first.normal;
    p2 = near_vox - d2 * second.normal;
    c.gap_vox = -(d1 + d2);
    if (!c.normal.allFinite()) return std::nullopt;
  }
  c.point_vox = 0.5 * (p1 + p2);
  return c;
}

}  // namespace avatar
