#include "avatar/imaging/grain_tracking.h"

#include "avatar/imaging/cubic_interpolation.h"
#include "avatar/imaging/edge_profile.h"
#include "avatar/imaging/least_squares_functor.h"

#include <unsupported/Eigen/NonLinearOptimization>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

namespace avatar {

namespace {

struct ShellPoint {
  Eigen::Vector3d offset_vox;  ///< x_a - c, image axes, old avatar voxels
  double phiOld = 0.0;  ///< the value phi_new must match there (an intensity in the images fit)
  double weight = 1.0;  ///< of its residual: the inverse of phi_new's noise there (image tracking)
};

// R(r) p for the unit quaternion (sqrt(1 - r.r), r), and its derivative along r_i.
Eigen::Vector3d rotate(const Eigen::Vector3d& r, const Eigen::Vector3d& p) {
  const double w = std::sqrt(std::max(0.0, 1.0 - r.squaredNorm()));
  const Eigen::Vector3d rp = r.cross(p);
  return p + 2.0 * w * rp + 2.0 * r.cross(rp);
}

/// phi_new (old avatar voxels; the new image's normalised intensity in the images fit) and,
/// when `gradient` is given, its gradient at a point given in old avatar voxels, world axes
/// (residual-only evaluations of the fit skip the gradient).
using NewLevelSet =
    std::function<bool(const Eigen::Vector3d& x_vox, double& phi, Eigen::Vector3d* gradient)>;

struct MismatchFunctor : DynamicLeastSquaresFunctor {
  const std::vector<ShellPoint>* points;
  NewLevelSet phiNew;
  Eigen::Vector3d centre_vox;  ///< the old centroid, old avatar voxels, world axes

  int inputs() const { return 6; }
  int values() const { return int(points->size()); }

  void sample(const Eigen::VectorXd& x, std::size_t a, double& residual,
              Eigen::Vector3d* gradient) const {
    const ShellPoint& p = (*points)[a];
    const Eigen::Vector3d moved = centre_vox + x.head<3>() + rotate(x.tail<3>(), p.offset_vox);
    double phi = 0.0;
    if (gradient) gradient->setZero();
    phiNew(moved, phi, gradient);
    residual = p.weight * (phi - p.phiOld);
    if (gradient) *gradient *= p.weight;
  }

  int operator()(const Eigen::VectorXd& x, Eigen::VectorXd& f) const {
    for (std::size_t a = 0; a < points->size(); ++a) sample(x, a, f[Eigen::Index(a)], nullptr);
    return 0;
  }

  int df(const Eigen::VectorXd& x, Eigen::MatrixXd& jac) const {
    const Eigen::Vector3d r = x.tail<3>();
    const double w = std::sqrt(std::max(1e-12, 1.0 - r.squaredNorm()));
    for (std::size_t a = 0; a < points->size(); ++a) {
      double residual;
      Eigen::Vector3d g;
      sample(x, a, residual, &g);
      const Eigen::Vector3d& p = (*points)[a].offset_vox;
      const Eigen::Vector3d rp = r.cross(p);
      jac.block<1, 3>(Eigen::Index(a), 0) = g.transpose();
      for (int i = 0; i < 3; ++i) {
        const Eigen::Vector3d e = Eigen::Vector3d::Unit(i);
        const Eigen::Vector3d d = 2.0 * (-r[i] / w) * rp + 2.0 * w * e.cross(p) +
                                  2.0 * (e.cross(rp) + r.cross(e.cross(p)));
        jac(Eigen::Index(a), 3 + i) = g.dot(d);
      }
    }
    return 0;
  }
};

// Which of n points to keep so that at most maxCount remain (0: no cap): every k-th, k
// fractional, in their order (lattice order spreads them over the whole surface).
std::vector<std::size_t> everyKth(std::size_t n, std::size_t maxCount) {
  const double stride = (maxCount > 0 && n > maxCount) ? double(n) / double(maxCount) : 1.0;
  std::vector<std::size_t> kept;
  for (double q = 0.0; std::size_t(q) < n; q += stride) kept.push_back(std::size_t(q));
  return kept;
}

// Points of the old grain's shell: lattice points of its frame with phi in [lo, hi] (old voxels).
// blurShift_vox2 > 0: phi_old is moved by blurShift kappa, where a blurred image's edge lies
// (sigma^2 / 2 kappa inside a convex surface), so that it compares with the image's distance.
std::vector<ShellPoint> shellPoints(const PlacedGrain& before, double lo, double hi, double spacing,
                                    std::size_t maxPoints,
                                    const std::function<bool(const Eigen::Vector3d&)>& usable,
                                    double blurShift_vox2 = 0.0) {
  const Avatar& old = *before.avatar;
  const Eigen::Matrix3d rOld = before.orientation.toRotationMatrix();
  const Eigen::Vector3d centre = before.position_m / old.voxelSize_m();
  // One cached accessor for the whole lattice (visited x fastest, so consecutive samples share
  // sub-bricks): Avatar::sampleFrame starts a fresh one per sample, which made the band search
  // 80 % of a D = 40 grain's tracking time.
  SparseSdf::Accessor accessor(old.field());
  auto sampleAt = [&](const Eigen::Vector3d& m) { return old.sampleFrame(accessor, m); };
  // A lattice over the grain's box, visited only in coarse cells (4 x 4 x 4 points) whose centre
  // is near enough to the surface: D^2, not D^3, samples.
  std::vector<std::pair<Eigen::Vector3d, double>> band;  // frame point, phi
  constexpr int kCell = 4;
  const int n = int(std::ceil((old.boundingRadius_vox() + hi + 1.0) / (spacing * kCell))) * kCell;
  const double bandReach = std::max(std::abs(lo), std::abs(hi));
  const double reach = bandReach + 0.5 * std::sqrt(3.0) * kCell * spacing;
  for (int K = -n; K < n; K += kCell)
    for (int J = -n; J < n; J += kCell)
      for (int I = -n; I < n; I += kCell) {
        const Eigen::Vector3d c =
            (Eigen::Vector3d(I, J, K).array() + 0.5 * (kCell - 1)).matrix() * spacing;
        const PhiGrad sc = sampleAt(c);
        const double phiC = std::abs(double(sc.phi));
        if (phiC > reach) continue;  // beyond the band a sample is a bound on |phi|: safe
        for (int k = K; k < K + kCell; ++k)
          for (int j = J; j < J + kCell; ++j)
            for (int i = I; i < I + kCell; ++i) {
              const Eigen::Vector3d m = Eigen::Vector3d(i, j, k) * spacing;
              // A distance is 1-Lipschitz: |phi(m)| >= |phi(c)| - |m - c| (1.1: the
              // interpolant's slope may exceed 1 a little; only real samples at c bound).
              if (!sc.outsideBand && phiC - 1.1 * (m - c).norm() > bandReach) continue;
              const PhiGrad s = sampleAt(m);
              if (s.outsideBand || s.phi < lo || s.phi > hi) continue;
              band.emplace_back(m, double(s.phi));
            }
      }
  // At most maxPoints before the costlier per-point work below.
  std::vector<ShellPoint> points;
  for (const std::size_t q : everyKth(band.size(), maxPoints)) {
    const auto& [m, phi] = band[q];
    const Eigen::Vector3d offset = rOld * m;
    if (usable && !usable(centre + offset)) continue;
    double shift = 0.0;
    if (blurShift_vox2 > 0.0) {
      // kappa = div(grad phi / |grad phi|) by central differences of the sampled gradient.
      double kappa = 0.0;
      for (int a = 0; a < 3; ++a) {
        Eigen::Vector3f e = Eigen::Vector3f::Zero();
        e[a] = 0.5f;
        const PhiGrad gp = sampleAt(m + e.cast<double>()), gm = sampleAt(m - e.cast<double>());
        const Eigen::Vector3d np = Eigen::Vector3d(gp.grad[0], gp.grad[1], gp.grad[2]).normalized();
        const Eigen::Vector3d nm = Eigen::Vector3d(gm.grad[0], gm.grad[1], gm.grad[2]).normalized();
        kappa += np[a] - nm[a];
      }
      shift = blurShift_vox2 * std::clamp(kappa, -0.5, 0.5);
    }
    points.push_back({offset, phi + shift, 1.0});
  }
  return points;
}

GrainMotion fitMotion(const std::vector<ShellPoint>& points, const NewLevelSet& phiNew,
                      const Eigen::Vector3d& centre_vox, const Eigen::Vector3d& guess_vox,
                      double voxel_m, const TrackingOptions& options) {
  GrainMotion motion;
  motion.points = points.size();
  if (points.size() < 12) return motion;
  MismatchFunctor functor;
  functor.points = &points;
  functor.phiNew = phiNew;
  functor.centre_vox = centre_vox;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(6);
  x.head<3>() = guess_vox;
  Eigen::LevenbergMarquardt<MismatchFunctor> lm(functor);
  lm.parameters.maxfev = options.maxIterations;
  lm.parameters.xtol = 1e-10;
  lm.parameters.ftol = 1e-12;
  const auto status = lm.minimize(x);
  motion.iterations = int(lm.iter);
  using namespace Eigen::LevenbergMarquardtSpace;
  motion.converged = status == RelativeReductionTooSmall || status == RelativeErrorTooSmall ||
                     status == RelativeErrorAndReductionTooSmall || status == CosinusTooSmall ||
                     status == XtolTooSmall || status == FtolTooSmall;
  Eigen::VectorXd f(points.size());
  functor(x, f);
  for (std::size_t a = 0; a < points.size(); ++a) f[Eigen::Index(a)] /= points[a].weight;
  motion.residual_vox = std::sqrt(f.squaredNorm() / double(points.size()));
  motion.translation_m = x.head<3>() * voxel_m;
  const Eigen::Vector3d r = x.tail<3>();
  const double w = std::sqrt(std::max(0.0, 1.0 - r.squaredNorm()));
  motion.rotation = Eigen::AngleAxisd(Eigen::Quaterniond(w, r.x(), r.y(), r.z()).normalized());
  return motion;
}

// The old image's own voxels in the old grain's edge band against the new image at the moved
// points: no segmented surface in the residual at all, only the two scans' intensities, each
// normalised by its grain's contrast (u = (I - v) / (g - v)).
GrainMotion trackGrainImageToImage(const PlacedGrain& before, const ImageLevelSet& beforeImage,
                                   const ImageLevelSet& afterImage, const Eigen::Vector3d& guess_m,
                                   const std::function<bool(const Eigen::Vector3d&)>& usableBefore,
                                   const std::function<bool(const Eigen::Vector3d&)>& usableAfter,
                                   const TrackingOptions& options) {
  const Volume& oldImage = *beforeImage.image;
  const Volume& newImage = *afterImage.image;
  const Avatar& old = *before.avatar;
  const double v0 = old.voxelSize_m(), vi = oldImage.voxelSize_m;
  const double scale = vi / v0;  // old avatar voxels per image voxel
  const double sigmaOld = std::max(0.3, beforeImage.phases.edgeBlur_vox) * scale;
  const Eigen::Matrix3d toFrame = before.orientation.conjugate().toRotationMatrix();
  const Eigen::Vector3d centreOld = before.position_m / v0;
  const double reachIn = options.imagesFitBand * sigmaOld;
  const double reachOut = std::min(reachIn, double(old.field().band().exterior_vox) - 0.1);
  const double radius_img = (old.boundingRadius_vox() + reachOut + 1.0) / scale;
  const Eigen::Vector3d centre_img = centreOld / scale;
  const Eigen::Vector3d guess_img = guess_m / vi;
  const Eigen::Vector3i lo = (centre_img.array() - radius_img).floor().cast<int>().max(0);
  const Eigen::Vector3i hi =
      (centre_img.array() + radius_img).ceil().cast<int>().min((oldImage.dims.array() - 1));
  const double vOld = beforeImage.phases.voidMean, cOld = beforeImage.phases.grainMean - vOld;
  const double vNew = afterImage.phases.voidMean, cNew = afterImage.phases.grainMean - vNew;
  // The voxels of the old image whose centres lie in the old avatar's edge band, found in
  // blocks of 2^3: a block is sampled only where the field stores a block within a voxel of it
  // (a sample is real only where all its stencil's values are, the nearest among them too;
  // beyond the band the clamped values bound no distance, so they cannot cull), then each voxel
  // by one lookup of its nearest value before its full stencil is sampled. A grain accessor:
  // image voxels visit the frame obliquely, which its 32^3 cache suits better than the 8^3 one.
  constexpr int kBlock = 2;
  const double blockReach = 0.5 * std::sqrt(3.0) * (kBlock - 1) * scale + 1.0;
  std::vector<Eigen::Vector3i> candidates;  // voxels that pass both cheap screens
  for (int K = lo.z(); K <= hi.z(); K += kBlock)
    for (int J = lo.y(); J <= hi.y(); J += kBlock)
      for (int I = lo.x(); I <= hi.x(); I += kBlock) {
        const Eigen::Vector3d blockCentre =
            (Eigen::Vector3d(I, J, K).array() + 0.5 * (kBlock - 1)).matrix() * scale - centreOld;
        const Eigen::Vector3d centreIndex =
            toFrame * blockCentre + old.originIndex().cast<double>();
        if (!old.field().anyBlockStored(
                (centreIndex.array() - blockReach).floor().cast<int>().matrix(),
                (centreIndex.array() + blockReach).ceil().cast<int>().matrix()))
          continue;
        for (int k = K; k < std::min(K + kBlock, hi.z() + 1); ++k)
          for (int j = J; j < std::min(J + kBlock, hi.y() + 1); ++j)
            for (int i = I; i < std::min(I + kBlock, hi.x() + 1); ++i) {
              const Eigen::Vector3d frame =
                  toFrame * (Eigen::Vector3d(i, j, k) * scale - centreOld);
              // One lookup first: the nearest voxel's value, within 0.96 of phi here (half a
              // diagonal, 1.1 for the interpolant's slope); not real means the sample is not.
              const Eigen::Vector3d index = frame + old.originIndex().cast<double>();
              float nearest = 0.f;
              if (!old.field().value(int(std::lround(index.x())), int(std::lround(index.y())),
                                     int(std::lround(index.z())), nearest) ||
                  nearest < -reachIn - 0.96 || nearest > reachOut + 0.96)
                continue;
              candidates.emplace_back(i, j, k);
            }
      }
  // The full stencil samples are most of the search's cost. Where the screens pass many more
  // voxels than the cap keeps, only every k-th candidate is sampled, kCandidatesPerPoint times
  // the cap of them (of which every k-th is kept below). Measured at 5 % noise: D = 20 about
  // 6,800 candidates, all sampled, 3,600 points (all kept); D = 30 15,300 and D = 40 27,600, of
  // which 12,000 sampled give 6,500 points.
  constexpr std::size_t kCandidatesPerPoint = 3;
  const auto accessor = std::make_unique<SparseSdf::GrainAccessor>(old.field());
  std::vector<ShellPoint> points;
  for (const std::size_t q :
       everyKth(candidates.size(), kCandidatesPerPoint * options.imagesFitMaxPoints)) {
    const Eigen::Vector3i& v = candidates[q];
    const Eigen::Vector3d y_img = v.cast<double>();
    const Eigen::Vector3d offset = y_img * scale - centreOld;
    const PhiGrad s = old.sampleFrame(*accessor, toFrame * offset);
    if (s.outsideBand || s.phi < -reachIn || s.phi > reachOut) continue;
    if (usableBefore && !usableBefore(y_img)) continue;
    if (usableAfter && !usableAfter(y_img + guess_img)) continue;
    points.push_back({offset, (double(oldImage.at(v.x(), v.y(), v.z())) - vOld) / cOld, 1.0});
  }
  if (options.imagesFitMaxPoints > 0 && points.size() > options.imagesFitMaxPoints) {
    std::vector<ShellPoint> kept;
    for (const std::size_t q : everyKth(points.size(), options.imagesFitMaxPoints))
      kept.push_back(points[q]);
    points = std::move(kept);
  }
  // The new image about where the grain went, as cubic B-spline coefficients. The box reaches
  // 3 voxels beyond the grain's bounding sphere and band: the prefilter's mirrored ends fade as
  // 0.27 per voxel, from where the image is mostly void already.
  const Eigen::Vector3d newCentre_img = centre_img + guess_img;
  const Eigen::Vector3i boxLo =
      (newCentre_img.array() - radius_img - 3.0).floor().cast<int>().max(0);
  const Eigen::Vector3i boxHi =
      (newCentre_img.array() + radius_img + 3.0).ceil().cast<int>().min(newImage.dims.array() - 1);
  const std::shared_ptr<const Volume> coefficients =
      std::make_shared<const Volume>(bSplineCoefficients(newImage, boxLo, boxHi));
  const Eigen::Vector3d boxOrigin = boxLo.cast<double>();
  const NewLevelSet intensity = [coefficients, boxOrigin, scale, vNew, cNew](
                                    const Eigen::Vector3d& x, double& value,
                                    Eigen::Vector3d* gradient) {
    Eigen::Vector3d dI;
    value = (bSplineAt(*coefficients, x / scale - boxOrigin, dI) - vNew) / cNew;
    if (gradient) *gradient = dI / (scale * cNew);
    return true;
  };
  GrainMotion m = fitMotion(points, intensity, centreOld, guess_m / v0, v0, options);
  m.residual_vox *= sigmaOld * std::sqrt(2.0 * M_PI);  // at the edge's steepest slope
  return m;
}

}  // namespace

GrainMotion trackGrain(const PlacedGrain& before, const PlacedGrain& after,
                       const TrackingOptions& options) {
  const double v0 = before.avatar->voxelSize_m(), v1 = after.avatar->voxelSize_m();
  const std::vector<ShellPoint> points =
      shellPoints(before, -options.shellInside_vox, options.shellOutside_vox,
                  options.pointSpacing_vox, options.maxPoints, {});
  const Eigen::Matrix3d toAfterFrame = after.orientation.conjugate().toRotationMatrix() * (v0 / v1);
  const Eigen::Vector3d afterCentre = after.position_m / v0;
  const double scale = v0 / v1;  // new voxels per old voxel
  // Every fit iteration samples the same shell, moved a little: a grain accessor keeps the whole
  // band decoded after the first (bench vdb: 0.87x a dense array warm, against ~2x fresh).
  const std::shared_ptr<SparseSdf::GrainAccessor> accessor =
      std::make_shared<SparseSdf::GrainAccessor>(after.avatar->field());
  const AvatarPtr afterAvatar = after.avatar;
  const NewLevelSet phiNew = [=](const Eigen::Vector3d& x, double& phi, Eigen::Vector3d* g) {
    const PhiGrad s = afterAvatar->sampleFrame(*accessor, toAfterFrame * (x - afterCentre));
    phi = double(s.phi) / scale;
    if (g) *g = toAfterFrame.transpose() * Eigen::Vector3d(s.grad[0], s.grad[1], s.grad[2]) / scale;
    return !s.outsideBand;
  };
  return fitMotion(points, phiNew, before.position_m / v0,
                   (after.position_m - before.position_m) / v0, v0, options);
}

GrainMotion trackGrainInImage(const PlacedGrain& before, const ImageLevelSet& after,
                              const Eigen::Vector3d& guess_m,
                              const std::function<bool(const Eigen::Vector3d&)>& usable,
                              const TrackingOptions& options) {
  const Volume& image = *after.image;
  const double v0 = before.avatar->voxelSize_m(), vi = image.voxelSize_m;
  const double sigma_vox = std::max(0.3, after.phases.edgeBlur_vox);  // image voxels
  const double band = options.edgeBand * sigma_vox * vi / v0;         // old avatar voxels
  const double sigmaOld = sigma_vox * vi / v0;
  std::vector<ShellPoint> points =
      shellPoints(before, -band, band, options.pointSpacing_vox, options.maxPoints, usable,
                  0.5 * sigmaOld * sigmaOld);
  const double scale = vi / v0;  // old avatar voxels per image voxel
  const PhaseModel phases = after.phases;
  const NewLevelSet phiNew = [&image, phases, scale](const Eigen::Vector3d& x, double& phi,
                                                     Eigen::Vector3d* grad) {
    Eigen::Vector3d dI;
    const double I = catmullRom(image, x / scale, dI);
    double slope = 0.0;
    phi = edgeDistance_vox(I, phases, &slope) * scale;         // image voxels -> old avatar voxels
    if (grad) *grad = slope * dI;                              // the voxel scales cancel
    return true;
  };
  // Weighted least squares: phi_new = -sigma Phi^-1(I) amplifies the image noise by
  // 1 / Phi'(d / sigma), so each residual is weighted by exp(-d^2 / 2 sigma^2) (measured at
  // D = 20 with 5 % noise: rotation error 0.28 -> 0.26 degree).
  for (ShellPoint& p : points)
    p.weight = std::exp(-0.5 * p.phiOld * p.phiOld / (sigmaOld * sigmaOld));
  return fitMotion(points, phiNew, before.position_m / v0, guess_m / v0, v0, options);
}

GrainMotion trackGrainBetweenImages(const PlacedGrain& before, const ImageLevelSet& beforeImage,
                                    const PlacedGrain& after, const ImageLevelSet& afterImage,
                                    const std::function<bool(const Eigen::Vector3d&)>& usableBefore,
                                    const std::function<bool(const Eigen::Vector3d&)>& usableAfter,
                                    const TrackingOptions& options) {
  const Eigen::Vector3d guess = after.position_m - before.position_m;
  if (options.imageFit == TrackingOptions::ImageFit::Images)
    return trackGrainImageToImage(before, beforeImage, afterImage, guess, usableBefore, usableAfter,
                                  options);
  const GrainMotion forward = trackGrainInImage(before, afterImage, guess, usableBefore, options);
  if (before.avatar->equivalentDiameter_vox() >= options.bothWaysBelowDiameter_vox) return forward;
  const GrainMotion back = trackGrainInImage(after, beforeImage, -guess, usableAfter, options);
  // x -> cB + tB + RB (x - cB) carries the new avatar into the old image; its inverse, about the
  // old centroid cA: R = RB^T, t = cB + RB^T (cA - cB - tB) - cA. Averaged with the forward fit.
  const Eigen::Vector3d& cA = before.position_m;
  const Eigen::Vector3d& cB = after.position_m;
  const Eigen::Matrix3d backT = back.rotation.toRotationMatrix().transpose();
  const Eigen::Vector3d inverseTranslation = cB + backT * (cA - cB - back.translation_m) - cA;
  GrainMotion m = forward;
  m.translation_m = 0.5 * (forward.translation_m + inverseTranslation);
  m.rotation = Eigen::AngleAxisd(
      Eigen::Quaterniond(forward.rotation).slerp(0.5, Eigen::Quaterniond(back.rotation.inverse())));
  m.residual_vox = std::sqrt(
      0.5 * (forward.residual_vox * forward.residual_vox + back.residual_vox * back.residual_vox));
  m.points = forward.points + back.points;
  m.iterations = forward.iterations + back.iterations;
  m.converged = forward.converged && back.converged;
  return m;
}

std::vector<int> matchGrains(const std::vector<PlacedGrain>& before,
                             const std::vector<PlacedGrain>& after, double maxDistance_m) {
  // Candidates from a sweep along x (sorted once): O(N log N + N k) for N grains.
  std::vector<std::size_t> byX(after.size());
  for (std::size_t b = 0; b < after.size(); ++b) byX[b] = b;
  std::sort(byX.begin(), byX.end(), [&](std::size_t p, std::size_t q) {
    return after[p].position_m.x() < after[q].position_m.x() ||
           (after[p].position_m.x() == after[q].position_m.x() && p < q);
  });
  std::vector<double> xs(after.size());
  for (std::size_t s = 0; s < byX.size(); ++s) xs[s] = after[byX[s]].position_m.x();
  std::vector<int> match(before.size(), -1);
  for (std::size_t a = 0; a < before.size(); ++a) {
    double best = maxDistance_m;
    const double va = before[a].avatar->volume_m3();
    const double x = before[a].position_m.x();
    for (auto it = std::lower_bound(xs.begin(), xs.end(), x - maxDistance_m);
         it != xs.end() && *it <= x + maxDistance_m; ++it) {
      const std::size_t b = byX[std::size_t(it - xs.begin())];
      const double vb = after[b].avatar->volume_m3();
      if (std::abs(vb - va) > 0.2 * va) continue;
      const double d = (after[b].position_m - before[a].position_m).norm();
      if (d < best || (d == best && match[a] >= 0 && int(b) < match[a])) {
        best = d;
        match[a] = int(b);
      }
    }
  }
  return match;
}

}  // namespace avatar
