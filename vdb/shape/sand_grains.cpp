#include "avatar/vdb/shape/sand_grains.h"

#include <cmath>
#include <random>
#include <stdexcept>

namespace avatar {

namespace {

struct Wave {
  Eigen::Vector3d direction;
  double frequency, phase, amplitude;
};

/// Cells per cube edge of the analytic mesh used for calibration: enough to resolve degree 8.
constexpr int kCalibrationMesh = 24;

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
    const double k = 2.0 + 6.0 * uni(rng);
    w.frequency = M_PI * k;
    w.phase = 2.0 * M_PI * uni(rng);
    w.amplitude = std::pow(k, -model.spectralSlope);
    power += 0.5 * w.amplitude * w.amplitude;
  }
  const double norm = model.roughness / std::sqrt(power);
  for (Wave& w : waves) w.amplitude *= norm;
  return [axes, waves](const Eigen::Vector3d& u) {
    double f = 0.0;
    for (const Wave& w : waves) f += w.amplitude * std::cos(w.frequency * u.dot(w.direction) + w.phase);
    return std::exp(f) / std::sqrt(u.cwiseQuotient(axes).squaredNorm());
  };
}

ShapeMedians modelMedians(const SandGrainModel& model, int batch, uint64_t seed) {
  std::vector<double> f, e, s, c;
  for (int g = 0; g < batch; ++g) {
    const ShapeStatistics st =
        shapeStatistics(starShapedMesh(sandGrainRadius(model, 20.0, seed + uint64_t(g)), kCalibrationMesh));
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
  for (double slope : {0.5, 1.0, 1.5, 2.0, 3.0}) {
    SandGrainModel m = model;
    m.spectralSlope = slope;
    double lo = 0.0, hi = 0.6;
    for (int it = 0; it < 10; ++it) {
      m.roughness = 0.5 * (lo + hi);
      (modelMedians(m, batch, seed).convexity > target.convexity ? lo : hi) = m.roughness;
    }
    m.roughness = 0.5 * (lo + hi);
    const double miss = std::abs(std::log(modelMedians(m, batch, seed).sphericity / target.sphericity));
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
