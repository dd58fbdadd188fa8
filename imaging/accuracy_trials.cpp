#include "avatar/imaging/accuracy_trials.h"

#include "avatar/imaging/grain_tracking.h"
#include "avatar/imaging/image_contacts.h"
#include "avatar/imaging/scan_to_avatars.h"
#include "avatar/imaging/synthetic_scan.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <stdexcept>

namespace avatar {

namespace {

constexpr double kVoxel_m = 1e-5;

Eigen::Vector3d randomUnit(std::mt19937& rng) {
  std::normal_distribution<double> n;
  Eigen::Vector3d v(n(rng), n(rng), n(rng));
  return v.normalized();
}

ScanOptions scanOptions(const TrialScan& t, uint32_t seed) {
  ScanOptions o;
  o.psfSigma_vox = t.psfSigma_vox;
  o.noiseFraction = t.noiseFraction;
  o.seed = seed;
  return o;
}

ScanGeometry cubeScan(int n) {
  ScanGeometry g;
  g.dims = Eigen::Vector3i(n, n, n);
  g.voxelSize_m = kVoxel_m;
  return g;
}

// The segmented grain nearest a point (image voxels).
const ImagedGrain& nearestGrain(const ImagingResult& r, const Eigen::Vector3d& point_vox) {
  if (r.grains.empty()) throw std::runtime_error("trial: segmentation found no grain");
  const ImagedGrain* best = &r.grains[0];
  for (const ImagedGrain& g : r.grains)
    if ((g.grain.position_m / kVoxel_m - point_vox).norm() <
        (best->grain.position_m / kVoxel_m - point_vox).norm())
      best = &g;
  return *best;
}

// Signed distance (a lower bound) of a box of half-sizes h centred at the origin.
double boxPhi(const Eigen::Vector3d& p, const Eigen::Vector3d& h) {
  const Eigen::Vector3d q = p.cwiseAbs() - h;
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

// A grain with sand-like proportions (semi-axes 1 : 0.78 : 0.6, about the Sand Atlas medians of
// I/L and S/I) and six random cubic bumps of up to 12 %: rotation is only as observable as the
// shape is far from a sphere, so a round trial grain would measure its roundness.
AvatarPtr trialGrain(double diameter_vox, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> amp(-0.12, 0.12);
  std::normal_distribution<double> n(0.0, 1.0);
  const Eigen::Vector3d semi(1.0, 0.78, 0.6);
  Eigen::Vector3d dirs[6];
  double amps[6];
  for (int k = 0; k < 6; ++k) {
    dirs[k] = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
    amps[k] = amp(rng);
  }
  const double r0 = 0.5 * diameter_vox / std::cbrt(semi.prod());
  AvatarOptions o;
  o.material.voxelSize_m = kVoxel_m;
  o.seed = seed;
  return makeStarShapedAvatar(
      [&](const Eigen::Vector3d& u) {
        double r = r0 / u.cwiseQuotient(semi).norm();
        for (int k = 0; k < 6; ++k) r *= 1.0 + amps[k] * std::pow(u.dot(dirs[k]), 3);
        return r;
      },
      o);
}

// The grain of a tracking trial and its two poses: the same seed gives the same grain, scan box,
// first pose and motion to trackingTrial and trackingBound.
struct TrackingTrialSetup {
  AvatarPtr grain;
  int n = 0;  ///< scan box, voxels along each axis
  Eigen::Vector3d centre = Eigen::Vector3d::Zero(), shift_vox = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q0 = Eigen::Quaterniond::Identity();
  Eigen::AngleAxisd turn{0.0, Eigen::Vector3d::UnitZ()};
};

TrackingTrialSetup trackingTrialSetup(const TrialScan& t) {
  std::mt19937 rng(t.seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  TrackingTrialSetup s;
  s.grain = trialGrain(t.diameter_vox, t.seed);
  s.n = int(std::ceil(2.0 * s.grain->boundingRadius_vox() + 10.0));
  s.centre = Eigen::Vector3d::Constant(0.5 * (s.n - 1)) + Eigen::Vector3d(u(rng), u(rng), u(rng)) -
             Eigen::Vector3d::Constant(0.5);
  s.q0 = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI * u(rng), randomUnit(rng)));
  s.shift_vox = 2.0 * u(rng) * randomUnit(rng);
  s.turn = Eigen::AngleAxisd(5.0 * M_PI / 180.0 * u(rng), randomUnit(rng));
  return s;
}

// Mean norm of a zero-mean Gaussian vector of covariance `c` (Monte Carlo, fixed seed: the same
// number every call).
double meanNorm(const Eigen::Matrix3d& c) {
  const Eigen::Matrix3d l = Eigen::LLT<Eigen::Matrix3d>(c).matrixL();
  std::mt19937 rng(12345);
  std::normal_distribution<double> n;
  constexpr int kSamples = 20000;
  double sum = 0.0;
  for (int k = 0; k < kSamples; ++k) sum += (l * Eigen::Vector3d(n(rng), n(rng), n(rng))).norm();
  return sum / kSamples;
}

}  // namespace

std::string contactTypeName(ContactType type) {
  switch (type) {
    case ContactType::ConvexConvex:
      return "convex-convex";
    case ContactType::ConvexFlat:
      return "convex-flat";
    case ContactType::ConvexConcave:
      return "convex-concave";
  }
  return "convex-convex";
}

TrackingTrialResult trackingTrial(const TrialScan& t, const TrackingOptions& options) {
  const TrackingTrialSetup s = trackingTrialSetup(t);
  const AvatarPtr& grain = s.grain;
  const Eigen::Vector3d &centre = s.centre, &shift_vox = s.shift_vox;
  const Eigen::AngleAxisd& turn = s.turn;
  const PlacedGrain a{grain, centre * kVoxel_m, s.q0};
  const PlacedGrain bMoved{grain, (centre + shift_vox) * kVoxel_m, Eigen::Quaterniond(turn) * s.q0};
  const ScanGeometry geometry = cubeScan(s.n);
  ImagingOptions io;
  io.keepFilteredImage = true;
  const ImagingResult ra = scanToAvatars(
      renderScan(scanObjects({a}, geometry), geometry, scanOptions(t, t.seed * 2 + 1)), io);
  const ImagingResult rb = scanToAvatars(
      renderScan(scanObjects({bMoved}, geometry), geometry, scanOptions(t, t.seed * 2 + 2)), io);
  const ImagedGrain& ga = nearestGrain(ra, centre);
  const ImagedGrain& gb = nearestGrain(rb, centre + shift_vox);
  const auto start = std::chrono::steady_clock::now();
  const GrainMotion m =
      trackGrainBetweenImages(ga.grain, ImageLevelSet{&ra.filtered, grainPhases(ra, ga)}, gb.grain,
                              ImageLevelSet{&rb.filtered, grainPhases(rb, gb)}, {}, {}, options);
  const auto stop = std::chrono::steady_clock::now();
  // True motion about the segmented old centroid c': t = T + (R - I)(c' - c).
  const Eigen::Vector3d cFound = ga.grain.position_m / kVoxel_m;
  const Eigen::Vector3d tTrue =
      shift_vox + (turn.toRotationMatrix() - Eigen::Matrix3d::Identity()) * (cFound - centre);
  TrackingTrialResult r;
  r.translationError_vox = (m.translation_m / kVoxel_m - tTrue).norm();
  r.rotationError_deg =
      Eigen::AngleAxisd(m.rotation.toRotationMatrix() * turn.toRotationMatrix().transpose())
          .angle() *
      180.0 / M_PI;
  r.trackingTime_ms = std::chrono::duration<double, std::milli>(stop - start).count();
  r.converged = m.converged;
  return r;
}

Eigen::Matrix<double, 6, 6> poseFisherInformation(const PlacedGrain& grain,
                                                  const ScanGeometry& geometry,
                                                  const ScanOptions& options) {
  // F = J^T J / n^2, J the derivatives of the noise-free voxel intensities by central
  // differences of exact partial-volume renders (0.2 voxel, 0.5 degree: the renders are smooth in
  // the pose; halving both steps changes the trial bounds by < 1 %).
  const double noise =
      options.noiseFraction * std::abs(double(options.grainIntensity - options.voidIntensity));
  if (!(noise > 0.0)) throw std::invalid_argument("pose Fisher information: needs noise > 0");
  ScanOptions clean = options;
  clean.noiseFraction = 0.0;
  auto render = [&](const Eigen::Vector3d& shift_vox, const Eigen::Vector3d& turn_rad) {
    const double angle = turn_rad.norm();
    PlacedGrain g = grain;
    g.position_m += shift_vox * geometry.voxelSize_m;
    if (angle > 0)
      g.orientation =
          Eigen::Quaterniond(Eigen::AngleAxisd(angle, turn_rad / angle)) * g.orientation;
    return renderScan(scanObjects({g}, geometry), geometry, clean);
  };
  const double step_vox = 0.2, step_rad = 0.5 * M_PI / 180.0;
  std::vector<Eigen::VectorXd> d(6);
  for (int k = 0; k < 6; ++k) {
    const Eigen::Vector3d e = Eigen::Vector3d::Unit(k % 3) * (k < 3 ? step_vox : step_rad);
    const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
    const Volume plus = k < 3 ? render(e, zero) : render(zero, e);
    const Volume minus = k < 3 ? render(-e, zero) : render(zero, -e);
    d[k].resize(Eigen::Index(plus.size()));
    for (std::size_t v = 0; v < plus.size(); ++v)
      d[k][Eigen::Index(v)] = (double(plus.values[v]) - double(minus.values[v])) / (2.0 * e.norm());
  }
  Eigen::Matrix<double, 6, 6> fisher;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) fisher(i, j) = d[i].dot(d[j]) / (noise * noise);
  return fisher;
}

TrackingBound trackingBound(const TrialScan& t) {
  const TrackingTrialSetup s = trackingTrialSetup(t);
  ScanOptions o = scanOptions(t, 0);
  o.subdivisions = 4;
  const Eigen::Matrix<double, 6, 6> covariance =
      poseFisherInformation({s.grain, s.centre * kVoxel_m, s.q0}, cubeScan(s.n), o).inverse();
  TrackingBound b;
  b.translation_vox = meanNorm(covariance.topLeftCorner<3, 3>());
  b.rotation_deg = meanNorm(covariance.bottomRightCorner<3, 3>()) * 180.0 / M_PI;
  // Two scans with independent noise, each pose known only to its bound: the relative motion's
  // covariance is the sum of the two.
  b.twoScanRotation_deg = std::sqrt(2.0) * b.rotation_deg;
  b.twoScanTranslation_vox = std::sqrt(2.0) * b.translation_vox;
  return b;
}

double contactNormalTrial(const TrialScan& t, ContactType type) {
  std::mt19937 rng(t.seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double d = t.diameter_vox, r = 0.5 * d;
  const Eigen::Matrix3d rot = Eigen::AngleAxisd(M_PI * u(rng), randomUnit(rng)).toRotationMatrix();
  // Geometry in a local frame (contact normal along -z from the sphere at the top), then rotated.
  Eigen::Vector3d sphereCentre, otherCentre, normalLocal(0, 0, -1);
  ScanObject other;
  double extent;
  const Eigen::Vector3d jitter =
      Eigen::Vector3d(u(rng), u(rng), u(rng)) - Eigen::Vector3d::Constant(0.5);
  if (type == ContactType::ConvexConvex) {
    sphereCentre = Eigen::Vector3d(0, 0, r);
    otherCentre = Eigen::Vector3d(0, 0, -r);
    extent = 2.0 * r;
  } else if (type == ContactType::ConvexFlat) {
    const Eigen::Vector3d half(0.7 * d, 0.7 * d, 0.25 * d);
    sphereCentre = Eigen::Vector3d(0, 0, r);
    otherCentre = Eigen::Vector3d(0, 0, -half.z());
    extent = std::max(half.norm(), 2.0 * r);
  } else {
    // A ball of radius 2.5 r with a spherical dimple of radius 2 r in its top (centre 0.5 r above
    // the ball's top, so the dimple is 1.5 r deep); the sphere sits in the dimple touching its
    // wall, up to 30 degrees off the axis.
    const double cup = 2.0 * r, body = 2.5 * r;
    const double tilt = M_PI / 6.0 * u(rng), azimuth = 2.0 * M_PI * u(rng);
    const Eigen::Vector3d down(std::sin(tilt) * std::cos(azimuth),
                               std::sin(tilt) * std::sin(azimuth), -std::cos(tilt));
    const Eigen::Vector3d dimple(0, 0, 0.5 * r), bodyCentre(0, 0, -body);
    sphereCentre = dimple + (cup - r) * down;
    normalLocal = down;
    otherCentre = bodyCentre;
    extent = body + 2.0 * r;
    other.phi_vox = [=](const Eigen::Vector3d& x) {
      const Eigen::Vector3d p = rot.transpose() * x;
      return std::max((p - bodyCentre).norm() - body, cup - (p - dimple).norm());
    };
  }
  if (type == ContactType::ConvexConvex) {
    other.phi_vox = [=](const Eigen::Vector3d& x) {
      return (rot.transpose() * x - otherCentre).norm() - r;
    };
  } else if (type == ContactType::ConvexFlat) {
    const Eigen::Vector3d half(0.7 * d, 0.7 * d, 0.25 * d);
    other.phi_vox = [=](const Eigen::Vector3d& x) {
      return boxPhi(rot.transpose() * x - otherCentre, half);
    };
  }
  const int n = int(std::ceil(2.0 * extent + 10.0));
  const Eigen::Vector3d mid = Eigen::Vector3d::Constant(0.5 * (n - 1)) + jitter;
  // Shift the local frame's origin to the image centre.
  auto phiOther = other.phi_vox;
  other.phi_vox = [phiOther, mid](const Eigen::Vector3d& x) { return phiOther(x - mid); };
  other.bounds_vox = Eigen::AlignedBox3d(mid.array() - extent, mid.array() + extent);
  const Eigen::Vector3d sphereWorld = mid + rot * sphereCentre;
  const ScanObject sphere = sphereObject(sphereWorld, r);
  const ScanGeometry geometry = cubeScan(n);
  const ImagingResult result =
      scanToAvatars(renderScan({sphere, other}, geometry, scanOptions(t, t.seed)));
  const ImagedGrain& gs = nearestGrain(result, sphereWorld);
  const ImagedGrain& go = nearestGrain(result, mid + rot * otherCentre);
  if (&gs == &go) throw std::runtime_error("trial: the two grains were segmented as one");
  ImageContactOptions co;
  co.touching_vox = 2.0;
  const std::size_t s = std::size_t(&gs - result.grains.data()),
                    o = std::size_t(&go - result.grains.data());
  const std::vector<ImageContact> contacts = imagedContacts(result, co);
  const auto contact = std::find_if(contacts.begin(), contacts.end(), [&](const ImageContact& c) {
    return c.first == std::min(s, o) && c.second == std::max(s, o);
  });
  if (contact == contacts.end())
    throw std::runtime_error("trial: no contact found between the touching grains");
  const Eigen::Vector3d truth = rot * normalLocal;
  return std::acos(std::min(1.0, std::abs(contact->normal.dot(truth)))) * 180.0 / M_PI;
}

SegmentationScore scoreSegmentation(const std::vector<PlacedGrain>& truth,
                                    const std::vector<PlacedGrain>& found, double scanVoxel_m) {
  SegmentationScore score;
  score.truthGrains = truth.size();
  score.foundGrains = found.size();
  auto nearest = [](const std::vector<PlacedGrain>& in, const Eigen::Vector3d& x) {
    int best = -1;
    double d = 1e300;
    for (std::size_t g = 0; g < in.size(); ++g) {
      const double e = (in[g].position_m - x).norm();
      if (e < d) d = e, best = int(g);
    }
    return best;
  };
  std::vector<double> volumeErrors;
  double sum2 = 0.0;
  std::size_t nodes = 0;
  for (std::size_t t = 0; t < truth.size(); ++t) {
    const int f = nearest(found, truth[t].position_m);
    if (f < 0 || nearest(truth, found[std::size_t(f)].position_m) != int(t)) continue;
    const double diameter = std::cbrt(6.0 * truth[t].avatar->volume_m3() / M_PI);
    if ((found[std::size_t(f)].position_m - truth[t].position_m).norm() > 0.25 * diameter) continue;
    const double vt = truth[t].avatar->volume_m3(), vf = found[std::size_t(f)].avatar->volume_m3();
    if (std::abs(vf - vt) > 0.2 * vt) continue;
    ++score.matched;
    volumeErrors.push_back(std::abs(vf - vt) / vt);
    const PlacedGrain& g = found[std::size_t(f)];
    for (const Eigen::Vector3f& n : g.avatar->nodes()) {
      const Eigen::Vector3d world =
          g.position_m + g.orientation * (n.cast<double>() * g.avatar->voxelSize_m());
      const double phi = phiWorld_m(truth[t], world) / scanVoxel_m;
      sum2 += phi * phi;
      ++nodes;
    }
  }
  score.matchedFraction = truth.empty() ? 0.0 : double(score.matched) / double(truth.size());
  if (!volumeErrors.empty()) {
    std::nth_element(volumeErrors.begin(),
                     volumeErrors.begin() + std::ptrdiff_t(volumeErrors.size() / 2),
                     volumeErrors.end());
    score.volumeErrorMedian = volumeErrors[volumeErrors.size() / 2];
  }
  score.surfaceRms_vox = nodes ? std::sqrt(sum2 / double(nodes)) : 0.0;
  return score;
}

}  // namespace avatar
