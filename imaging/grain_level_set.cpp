#include "avatar/imaging/grain_level_set.h"

#include "avatar/imaging/contact_splits.h"

#include "avatar/imaging/distance_transform.h"
#include "avatar/imaging/edge_profile.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace avatar {

namespace {

// Central-difference curvature kappa = div(grad phi / |grad phi|) at an interior voxel.
double curvature(const DenseSdf& p, int i, int j, int k) {
  const double px = 0.5 * (p.at(i + 1, j, k) - p.at(i - 1, j, k));
  const double py = 0.5 * (p.at(i, j + 1, k) - p.at(i, j - 1, k));
  const double pz = 0.5 * (p.at(i, j, k + 1) - p.at(i, j, k - 1));
  const double c = p.at(i, j, k);
  const double pxx = p.at(i + 1, j, k) - 2 * c + p.at(i - 1, j, k);
  const double pyy = p.at(i, j + 1, k) - 2 * c + p.at(i, j - 1, k);
  const double pzz = p.at(i, j, k + 1) - 2 * c + p.at(i, j, k - 1);
  const double pxy = 0.25 * (p.at(i + 1, j + 1, k) - p.at(i + 1, j - 1, k) - p.at(i - 1, j + 1, k) +
                             p.at(i - 1, j - 1, k));
  const double pxz = 0.25 * (p.at(i + 1, j, k + 1) - p.at(i + 1, j, k - 1) - p.at(i - 1, j, k + 1) +
                             p.at(i - 1, j, k - 1));
  const double pyz = 0.25 * (p.at(i, j + 1, k + 1) - p.at(i, j + 1, k - 1) - p.at(i, j - 1, k + 1) +
                             p.at(i, j - 1, k - 1));
  const double g2 = px * px + py * py + pz * pz;
  if (g2 < 1e-12) return 0.0;
  const double num = pxx * (py * py + pz * pz) + pyy * (px * px + pz * pz) +
                     pzz * (px * px + py * py) -
                     2 * (px * py * pxy + px * pz * pxz + py * pz * pyz);
  return num / std::pow(g2, 1.5);
}

}  // namespace

DenseSdf grainLevelSet(const Volume& image, const LabelField& labels, int32_t label,
                       const Eigen::Vector3i& regionLo, const Eigen::Vector3i& regionHi,
                       const PhaseModel& phases, const GrainSurfaceOptions& options,
                       const std::vector<const ContactSplit*>* splits) {
  if (phases.grainMean == phases.voidMean)
    throw std::invalid_argument("grain level set: grain and void have the same mean intensity");
  const Eigen::Vector3i lo = (regionLo.array() - options.margin_vox).max(0).matrix();
  const Eigen::Vector3i hi =
      (regionHi.array() + options.margin_vox).min(image.dims.array() - 1).matrix();
  const Eigen::Vector3i n = hi - lo + Eigen::Vector3i::Ones();
  const std::size_t count = std::size_t(n.prod());
  std::vector<uint8_t> own(count), allowed(count);
  Volume intensity(n, image.voxelSize_m);  // the box's image; its linear() indexes every box array
  for (int k = 0; k < n.z(); ++k)
    for (int j = 0; j < n.y(); ++j)
      for (int i = 0; i < n.x(); ++i) {
        const std::size_t c = intensity.linear(i, j, k);
        const std::size_t s = image.linear(lo.x() + i, lo.y() + j, lo.z() + k);
        const int32_t l = labels.labels[s];
        own[c] = l == label;
        allowed[c] = l == 0 || l == label;
        intensity.values[c] = image.values[s];
      }
  // Positive inside other grains: the signed distance to their watershed regions, except in the
  // necks of this grain's contacts, where it is the distance to the contact's split surface
  // (contact_splits.h) instead of to the watershed staircase.
  std::vector<float> others = signedDistanceOfMask(allowed, n);
  if (splits && !splits->empty()) {
    for (int k = 0; k < n.z(); ++k)
      for (int j = 0; j < n.y(); ++j)
        for (int i = 0; i < n.x(); ++i) {
          const std::size_t c = intensity.linear(i, j, k);
          if (std::abs(others[c]) >= 3.f) continue;
          const Eigen::Vector3d x(lo.x() + i, lo.y() + j, lo.z() + k);
          double split = -std::numeric_limits<double>::infinity();
          for (const ContactSplit* cs : *splits)
            if ((x - cs->neckCentre_vox).norm() < cs->neckRadius_vox + 4.0)
              split = std::max(split, cs->splitDistance(label, x));
          if (std::isfinite(split)) others[c] = float(split);
        }
  }
  const std::vector<float> ownDistance = signedDistanceOfMask(own, n);
  const float contrast = phases.grainMean - phases.voidMean;
  const float mid = phases.threshold();
  DenseSdf phi(lo, n, 0.f);
  phi.values = ownDistance;
  const float band = 3.f;
  for (float& v : phi.values) v = std::clamp(v, -band, band);

  // --- evolution ---
  DenseSdf next = phi;
  auto at = [&](const std::vector<float>& f, int i, int j, int k) { return f[intensity.linear(i, j, k)]; };
  // The edge map of the geodesic active contour: g = 1 / (1 + (|grad I| / lambda)^2) from central
  // differences of the (denoised) image, lambda a tenth of the contrast: ~0.07 on a blurred edge
  // (peak gradient C / (sigma sqrt(2 pi)), sigma ~1 voxel), ~0.97 in a phase denoised to ~1.5 %.
  std::vector<float> edgeStop;
  const bool geodesic = options.evolution == GrainEvolution::GeodesicActiveContour;
  if (geodesic) {
    edgeStop.assign(count, 1.f);
    const double lambda2 = std::pow(0.1 * double(contrast), 2);
    for (int k = 1; k + 1 < n.z(); ++k)
      for (int j = 1; j + 1 < n.y(); ++j)
        for (int i = 1; i + 1 < n.x(); ++i)
          edgeStop[intensity.linear(i, j, k)] =
              float(1.0 / (1.0 + double(intensity.centralGradient2(i, j, k)) / lambda2));
  }
  for (int step = 0; step < options.evolutionSteps; ++step) {
    for (int k = 1; k + 1 < n.z(); ++k)
      for (int j = 1; j + 1 < n.y(); ++j)
        for (int i = 1; i + 1 < n.x(); ++i) {
          const int I = lo.x() + i, J = lo.y() + j, K = lo.z() + k;
          const float c = phi.at(I, J, K);
          if (std::abs(c) >= band) continue;
          const float minus[3] = {c - phi.at(I - 1, J, K), c - phi.at(I, J - 1, K),
                                  c - phi.at(I, J, K - 1)};
          const float plus[3] = {phi.at(I + 1, J, K) - c, phi.at(I, J + 1, K) - c,
                                 phi.at(I, J, K + 1) - c};
          double kappaTerm = 0.0;
          if (options.curvatureWeight > 0.0) {
            double gc2 = 0.0;
            for (int a = 0; a < 3; ++a) gc2 += 0.25 * (minus[a] + plus[a]) * (minus[a] + plus[a]);
            kappaTerm = options.curvatureWeight * std::clamp(curvature(phi, I, J, K), -1.0, 1.0) *
                        std::sqrt(gc2);
          }
          double rate;
          if (geodesic) {
            // phi_t = g w kappa |grad phi| + grad g . grad phi: the front is carried down the edge
            // map's slope onto its valley (the edge) from either side, upwind per axis; no
            // balloon force, as the watershed region starts within a voxel or two of the edge.
            const float g = at(edgeStop, i, j, k);
            rate = g * kappaTerm;
            for (int a = 0; a < 3; ++a) {
              const int e[3] = {a == 0, a == 1, a == 2};
              const double dg = 0.5 * (at(edgeStop, i + e[0], j + e[1], k + e[2]) -
                                       at(edgeStop, i - e[0], j - e[1], k - e[2]));
              rate += dg * (dg < 0.0 ? minus[a] : plus[a]);  // velocity -grad g
            }
          } else {
            const float F = std::clamp((intensity.at(i, j, k) - mid) / (0.5f * contrast), -1.f, 1.f);
            double g2 = 0.0;
            for (int a = 0; a < 3; ++a) {
              const double m = F > 0 ? std::max(minus[a], 0.f) : std::min(minus[a], 0.f);
              const double p = F > 0 ? std::min(plus[a], 0.f) : std::max(plus[a], 0.f);
              g2 += m * m + p * p;
            }
            rate = -F * std::sqrt(g2) + kappaTerm;
          }
          const double updated = c + options.timeStep * rate;
          next.at(I, J, K) = float(std::clamp(std::max(updated, double(at(others, i, j, k))),
                                              -double(band), double(band)));
        }
    std::swap(phi.values, next.values);
    next.values = phi.values;
  }

  // --- sub-voxel placement on the mid-grey surface ---
  // Wherever the evolution's band reaches (it decides which edge is this grain's), phi becomes
  // the image's own distance to the edge: the inverted erf profile (exact for a blurred plane),
  // or the first-order (mid - I) / |grad I| when the blur is unknown.
  DenseSdf out = phi;
  for (int k = 1; k + 1 < n.z(); ++k)
    for (int j = 1; j + 1 < n.y(); ++j)
      for (int i = 1; i + 1 < n.x(); ++i) {
        const int I = lo.x() + i, J = lo.y() + j, K = lo.z() + k;
        if (std::abs(phi.at(I, J, K)) >= 0.95f * band) continue;
        double d;
        if (phases.edgeBlur_vox > 0.0) {
          d = edgeDistance_vox(intensity.at(i, j, k), phases);
        } else {
          const double g =
              std::max(std::sqrt(double(intensity.centralGradient2(i, j, k))), 0.1 * std::abs(double(contrast)));
          d = (mid - intensity.at(i, j, k)) / g * (contrast > 0 ? 1.0 : -1.0);
        }
        out.at(I, J, K) = float(std::clamp(d, -2.5, 2.5));
      }
  if (options.correctBlurBias && phases.edgeBlur_vox > 0.0) {
    const double shift = 0.5 * phases.edgeBlur_vox * phases.edgeBlur_vox;
    DenseSdf corrected = out;
    for (int k = 1; k + 1 < n.z(); ++k)
      for (int j = 1; j + 1 < n.y(); ++j)
        for (int i = 1; i + 1 < n.x(); ++i) {
          const int I = lo.x() + i, J = lo.y() + j, K = lo.z() + k;
          if (std::abs(out.at(I, J, K)) >= 1.5f) continue;
          corrected.at(I, J, K) =
              float(out.at(I, J, K) - shift * std::clamp(curvature(out, I, J, K), -0.5, 0.5));
        }
    out = std::move(corrected);
  }
  // Outside the own region grown by three voxels nothing belongs to this grain; nothing inside
  // another grain's region does either.
  for (std::size_t c = 0; c < count; ++c) {
    const float keepOut = std::max(others[c], ownDistance[c] - 3.f);
    out.values[c] = std::max(out.values[c], keepOut);
  }
  // The box's faces are outside (a grain cut by the image edge is closed there).
  for (int k = 0; k < n.z(); ++k)
    for (int j = 0; j < n.y(); ++j)
      for (int i = 0; i < n.x(); ++i)
        if (i == 0 || j == 0 || k == 0 || i + 1 == n.x() || j + 1 == n.y() || k + 1 == n.z()) {
          float& v = out.at(lo.x() + i, lo.y() + j, lo.z() + k);
          v = std::max(v, 0.5f);
        }
  return out;
}

namespace {

// Median over edge orientations (uniform on the sphere) of the central-difference gradient
// magnitude at the middle of a unit-contrast erf edge of blur sigma: component a spans
// 2 n_a along the normal, (Phi(n_a / sigma) - Phi(-n_a / sigma)) / 2.
double medianCentralGradient(double sigma) {
  constexpr int kDirections = 256;
  std::vector<double> g(kDirections);
  for (int d = 0; d < kDirections; ++d) {
    const double z = 1.0 - 2.0 * (d + 0.5) / kDirections, r = std::sqrt(1.0 - z * z);
    const double phi = d * M_PI * (3.0 - std::sqrt(5.0));  // Fibonacci sphere
    const double n[3] = {r * std::cos(phi), r * std::sin(phi), z};
    double g2 = 0.0;
    for (double na : n) g2 += std::pow(0.5 * std::erf(std::abs(na) / (sigma * std::sqrt(2.0))), 2);
    g[std::size_t(d)] = std::sqrt(g2);
  }
  std::nth_element(g.begin(), g.begin() + kDirections / 2, g.end());
  return g[kDirections / 2];
}

}  // namespace

double edgeBlurFromSteepness_vox(std::vector<float> steepness) {
  if (steepness.size() < 16) return 0.0;
  const auto middle = steepness.begin() + std::ptrdiff_t(steepness.size() / 2);
  std::nth_element(steepness.begin(), middle, steepness.end());
  const double steepest = *middle;
  if (!(steepest > 0.0)) return 0.0;
  // Bisection on sigma: the model's median over edge orientations falls as sigma grows.
  double lo = 0.2, hi = 8.0;
  if (steepest >= medianCentralGradient(lo)) return lo;  // sharper than the stencil resolves
  for (int it = 0; it < 40; ++it) {
    const double m = 0.5 * (lo + hi);
    (medianCentralGradient(m) > steepest ? lo : hi) = m;
  }
  return 0.5 * (lo + hi);
}

double estimateEdgeBlur_vox(const Volume& image, const PhaseModel& phases) {
  const float contrast = std::abs(phases.grainMean - phases.voidMean);
  if (contrast <= 0.f) return 0.0;
  // Central differences at the near-mid voxels only (no gradient volume: the scan may be large).
  const float mid = phases.threshold();
  const Eigen::Vector3i n = image.dims;
  std::vector<float> g;
  for (int k = 1; k + 1 < n.z(); ++k)
    for (int j = 1; j + 1 < n.y(); ++j)
      for (int i = 1; i + 1 < n.x(); ++i) {
        if (std::abs(image.at(i, j, k) - mid) >= 0.1f * contrast) continue;
        g.push_back(std::sqrt(image.centralGradient2(i, j, k)) / contrast);
      }
  return edgeBlurFromSteepness_vox(std::move(g));
}

}  // namespace avatar
