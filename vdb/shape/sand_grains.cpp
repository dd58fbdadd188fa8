#include "avatar/vdb/shape/sand_grains.h"

#include "avatar/vdb/level_set_mesh.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace avatar {

namespace {

struct Wave {
  Eigen::Vector3d direction;
  double frequency, phase, amplitude;
};

/// cos to ~1e-6, several times faster than std::cos: the random field calls it 24 times per
/// point, and any smooth periodic function serves it equally.
double fastCos(double x) {
  x -= 2.0 * M_PI * std::nearbyint(x / (2.0 * M_PI));  // [-pi, pi]
  const double h = 0.5 * x, h2 = h * h;                 // cos x = 2 cos^2(x/2) - 1, |x/2| <= pi/2
  const double c = 1.0 + h2 * (-1.0 / 2 + h2 * (1.0 / 24 + h2 * (-1.0 / 720 + h2 * (1.0 / 40320 + h2 * (-1.0 / 3628800)))));
  return 2.0 * c * c - 1.0;
}

/// Calibration grains are this many voxels across, as the avatars a test or a specimen uses.
constexpr double kCalibrationDiameter_vox = 20.0;

/// The grain's zero level set meshed as an avatar's is (the same OpenVDB voxelisation of the same
/// star-shaped mesh, the same mesher), without what statistics do not need: the principal-frame
/// pass, compression, nodes and mass properties. Several times faster than building the avatar.
TriangleMesh quickLevelSetMesh(const std::function<double(const Eigen::Vector3d&)>& radius) {
  return zeroLevelSetMesh(*levelSetFromMesh(starShapedGrainMesh(radius), 2.f, 2.f));
}

}  // namespace

std::function<double(const Eigen::Vector3d&)> sandGrainRadius(const SandGrainModel& model,
                                                               double diameter_vox, uint64_t seed) {
  if (model.ratios.empty()) throw std::invalid_argument("sand grain model has no (S/I, I/L) ratios to draw from");
  std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ull + 12345);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  const auto& pick = model.ratios[std::size_t(rng() % model.ratios.size())];
  const double flat = std::min(1.0, pick.first * model.flatnessScale);
  const double elong = std::min(1.0, pick.second * model.elongationScale);
  // Semi-axes 1 : I/L : S/L, scaled to the requested volume-equivalent diameter.
  Eigen::Vector3d axes(1.0, elong, elong * flat);
  axes *= 0.5 * diameter_vox / std::cbrt(axes.prod());
  std::vector<Wave> waves(24);
  double power = 0.0;
  for (Wave& w : waves) {
    w.direction = Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
    const double k = 2.0 + 8.0 * uni(rng);
    w.frequency = M_PI * k;
    w.phase = 2.0 * M_PI * uni(rng);
    w.amplitude = std::pow(k, -model.spectralSlope);
    power += 0.5 * w.amplitude * w.amplitude;
  }
  const double norm = model.roughness / std::sqrt(power);
  for (Wave& w : waves) w.amplitude *= norm;
  return [axes, waves](const Eigen::Vector3d& u) {
    double f = 0.0;
    for (const Wave& w : waves) f += w.amplitude * fastCos(w.frequency * u.dot(w.direction) + w.phase);
    return std::exp(f) / std::sqrt(u.cwiseQuotient(axes).squaredNorm());
  };
}

ShapeMedians modelMedians(const SandGrainModel& model, int batch, uint64_t seed) {
  std::vector<double> f, e, s, c;
  for (int g = 0; g < batch; ++g) {
    const ShapeStatistics st =
        shapeStatistics(quickLevelSetMesh(sandGrainRadius(model, kCalibrationDiameter_vox, seed + uint64_t(g))));
    f.push_back(st.flatness);
    e.push_back(st.elongation);
    s.push_back(st.sphericity);
    c.push_back(st.convexity);
  }
  return {median(f), median(e), median(s), median(c)};
}

SandGrainModel calibrateSandGrains(const std::vector<SandAtlasGrain>& table, int batch, uint64_t seed) {
  if (table.empty()) throw std::invalid_argument("calibrateSandGrains: the table is empty");
  const ShapeMedians target = medians(table);
  SandGrainModel model;
  for (const auto& g : table) model.ratios.emplace_back(g.flatness, g.elongation);
  // For each spectral slope, bisect the roughness to hit the median convexity (it falls
  // monotonically with roughness); keep the slope whose sphericity is closest.
  double bestMiss = 1e9;
  SandGrainModel best = model;
  for (double slope : {1.0, 2.0, 3.0}) {
    SandGrainModel m = model;
    m.spectralSlope = slope;
    // Regula falsi on convexity(roughness) - target, bracketed by a smooth and a very rough grain.
    double lo = 0.0, hi = 0.4;
    m.roughness = lo;
    double flo = modelMedians(m, batch, seed).convexity - target.convexity;
    m.roughness = hi;
    double fhi = modelMedians(m, batch, seed).convexity - target.convexity;
    ShapeMedians at{};
    for (int it = 0; it < 5 && flo * fhi < 0.0; ++it) {
      m.roughness = lo + (hi - lo) * flo / (flo - fhi);
      at = modelMedians(m, batch, seed);
      const double f = at.convexity - target.convexity;
      if (std::abs(f) < 0.004) break;
      (f > 0.0 ? lo : hi) = m.roughness;
      (f > 0.0 ? flo : fhi) = f;
    }
    if (at.sphericity == 0.0) continue;  // the target convexity is outside this slope's range
    const double miss = std::abs(std::log(at.sphericity / target.sphericity));
    if (miss < bestMiss) {
      bestMiss = miss;
      best = m;
    }
  }
  // Roughness rounds the grains a little: rescale the drawn ratios once to compensate.
  const ShapeMedians got = modelMedians(best, batch, seed);
  best.flatnessScale = target.flatness / got.flatness;
  best.elongationScale = target.elongation / got.elongation;
  return best;
}

AvatarPtr makeSandGrain(const SandGrainModel& model, double diameter_vox, uint64_t seed,
                        const AvatarOptions& options) {
  return makeStarShapedAvatar(sandGrainRadius(model, diameter_vox, seed), options);
}

}  // namespace avatar
