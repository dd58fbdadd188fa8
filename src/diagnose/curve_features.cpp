#include "avatar/dem/diagnose/curve_features.h"

#include "avatar/dem/diagnose/observations.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

namespace avatar {
namespace {

// Local linear fit of y(x) over the raw points within [c - w/2, c + w/2] (at least 3 points:
// the window widens where the data are sparse); returns value and slope at c. A linear fit, not
// a mean, so the ends of the range are not pulled toward the inside.
struct LocalFit {
  double value, slope;
};

LocalFit fitAt(const std::vector<double>& x, const std::vector<double>& y, double c, double w) {
  const std::size_t n = x.size();
  double half = 0.5 * w;
  for (int attempt = 0; attempt < 40; ++attempt, half *= 1.5) {
    const auto lo = std::lower_bound(x.begin(), x.end(), c - half) - x.begin();
    const auto hi = std::upper_bound(x.begin(), x.end(), c + half) - x.begin();
    if (hi - lo < 3 && !(lo == 0 && std::size_t(hi) == n)) continue;
    double s0 = 0, sx = 0, sxx = 0, sy = 0, sxy = 0;
    for (auto i = lo; i < hi; ++i) {
      const double dx = x[std::size_t(i)] - c, yi = y[std::size_t(i)];
      s0 += 1;
      sx += dx;
      sxx += dx * dx;
      sy += yi;
      sxy += dx * yi;
    }
    const double det = s0 * sxx - sx * sx;
    if (!(det > 1e-300 * (1 + s0 * sxx))) continue;  // all at one strain: widen
    return {(sxx * sy - sx * sxy) / det, (s0 * sxy - sx * sy) / det};
  }
  throw std::runtime_error("curve features: no two distinct axial strains to fit");
}

double rangeEnd(const TriaxialCurves& c, const FeatureOptions& o) {
  return o.maxAxialStrain > 0 ? std::min(o.maxAxialStrain, c.axialStrain.back())
                              : c.axialStrain.back();
}

}  // namespace

double interpolateCurve(const std::vector<double>& x, const std::vector<double>& y, double at) {
  if (at <= x.front()) return y.front();
  if (at >= x.back()) return y.back();
  const std::size_t k = std::size_t(std::upper_bound(x.begin(), x.end(), at) - x.begin());
  const double t = (at - x[k - 1]) / (x[k] - x[k - 1]);
  return y[k - 1] + t * (y[k] - y[k - 1]);
}

TriaxialCurves meanCurves(const std::vector<TriaxialCurves>& r) {
  if (r.empty()) throw std::invalid_argument("mean curves: no realisations");
  if (r.size() == 1) return r.front();
  double end = 1e300;
  for (const TriaxialCurves& c : r) end = std::min(end, c.axialStrain.back());
  bool stresses = true, tilts = true;  // averaged where every realisation has them
  std::vector<RadiusProfile> profiles;
  for (const TriaxialCurves& c : r) {
    stresses = stresses && c.q_Pa.size() == c.size() && c.p_Pa.size() == c.size();
    tilts = tilts && c.platenTilt_rad.size() == c.size() && c.size() > 0;
    profiles.push_back(c.finalRadius);
  }
  TriaxialCurves m;
  for (const TriaxialCurves& c : r)
    m.grainRotation_rad.insert(m.grainRotation_rad.end(), c.grainRotation_rad.begin(),
                               c.grainRotation_rad.end());
  const double n = double(r.size());
  for (double e : r.front().axialStrain) {
    if (e > end) break;
    double v = 0, ratio = 0, q = 0, p = 0;
    for (const TriaxialCurves& c : r) {
      v += interpolateCurve(c.axialStrain, c.volumetricStrain, e) / n;
      ratio += interpolateCurve(c.axialStrain, c.stressRatio, e) / n;
      if (!stresses) continue;
      q += interpolateCurve(c.axialStrain, c.q_Pa, e) / n;
      p += interpolateCurve(c.axialStrain, c.p_Pa, e) / n;
    }
    m.axialStrain.push_back(e);
    m.volumetricStrain.push_back(v);
    m.stressRatio.push_back(ratio);
    if (tilts) {
      double tilt = 0;
      for (const TriaxialCurves& c : r)
        tilt += interpolateCurve(c.axialStrain, c.platenTilt_rad, e) / n;
      m.platenTilt_rad.push_back(tilt);
    }
    if (!stresses) continue;
    m.q_Pa.push_back(q);
    m.p_Pa.push_back(p);
  }
  m.finalRadius = meanProfile(profiles);
  return m;
}

double& CurveFeatures::operator[](int k) {
  double* v[] = {&initialStiffness_Pa, &peakStressRatio,     &axialStrainAtPeak,
                 &maxDilatancyRate,    &criticalStressRatio, &finalVolumetricStrain,
                 &finalPlatenTilt_rad, &radiusBulging,       &medianGrainRotation_rad};
  return *v[k];
}

double CurveFeatures::operator[](int k) const { return (*const_cast<CurveFeatures*>(this))[k]; }

const std::array<const char*, CurveFeatures::kCount>& CurveFeatures::names() {
  static const std::array<const char*, kCount> n = {
      "initial_stiffness_Pa",  "peak_stress_ratio",     "axial_strain_at_peak",
      "max_dilatancy_rate",    "critical_stress_ratio", "final_volumetric_strain",
      "final_platen_tilt_rad", "radius_bulging",        "median_grain_rotation_rad"};
  return n;
}

double CurveFeatures::scale(int k, const CurveFeatures& m) {
  // Floors of the strain-like features: 1 % strain, a dilatancy rate of 0.1; of the
  // observations: 0.01 rad of tilt, 1 % bulging, 0.01 rad of rotation.
  const double floors[] = {0.0, 0.0, 0.01, 0.1, 0.0, 0.01, 0.01, 0.01, 0.01};
  return std::max(std::abs(m[k]), floors[k]);
}

bool CurveFeatures::absentMeansNone(int k) { return k == 6 || k == 7; }

SmoothedCurves smoothCurves(const TriaxialCurves& c, const FeatureOptions& o) {
  const double end = rangeEnd(c, o), start = c.axialStrain.front();
  const std::size_t points = std::size_t(std::floor((end - start) / o.gridStep)) + 1;
  if (points < 10 || end - start < 2 * o.smoothingWindow)
    throw std::runtime_error("the strain range " + std::to_string(end - start) +
                             " is too short for the smoothing window " +
                             std::to_string(o.smoothingWindow));
  SmoothedCurves s;
  for (std::size_t k = 0; k < points; ++k) {
    const double e = start + double(k) * o.gridStep;
    s.axialStrain.push_back(e);
    s.stressRatio.push_back(fitAt(c.axialStrain, c.stressRatio, e, o.smoothingWindow).value);
    s.q_Pa.push_back(fitAt(c.axialStrain, c.q_Pa, e, o.smoothingWindow).value);
    const LocalFit v = fitAt(c.axialStrain, c.volumetricStrain, e, o.smoothingWindow);
    s.volumetricStrain.push_back(v.value);
    s.dilatancyRate.push_back(v.slope);
    if (c.platenTilt_rad.size() == c.size())
      s.platenTilt_rad.push_back(
          fitAt(c.axialStrain, c.platenTilt_rad, e, o.smoothingWindow).value);
  }
  return s;
}

CurveFeatures curveFeatures(const TriaxialCurves& c, const FeatureOptions& o,
                            const std::string& what) {
  checkCurves(c, what);
  SmoothedCurves s;
  try {
    s = smoothCurves(c, o);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(what + ": " + e.what());
  }
  CurveFeatures f;
  const std::size_t n = s.axialStrain.size();
  const std::size_t peak = std::size_t(
      std::max_element(s.stressRatio.begin(), s.stressRatio.end()) - s.stressRatio.begin());
  f.peakStressRatio = s.stressRatio[peak];
  // The strain where the curve first comes within 5 % of its rise to the peak: the argmax
  // itself is ill-conditioned on a curve nearly flat after its peak (two 100-grain cells'
  // mean curve peaked at 6.8 % where twelve cells' peaked at 1.3 %).
  const double nearPeak =
      s.stressRatio.front() + 0.95 * (f.peakStressRatio - s.stressRatio.front());
  std::size_t reach = 0;
  while (reach < peak && s.stressRatio[reach] < nearPeak) ++reach;
  f.axialStrainAtPeak = s.axialStrain[reach];
  f.maxDilatancyRate = *std::max_element(s.dilatancyRate.begin(), s.dilatancyRate.end());
  f.finalVolumetricStrain = s.volumetricStrain.back();
  const double from =
      s.axialStrain.back() - o.criticalFraction * (s.axialStrain.back() - s.axialStrain.front());
  double sum = 0.0;
  int count = 0;
  for (std::size_t k = 0; k < n; ++k)
    if (s.axialStrain[k] >= from) {
      sum += s.stressRatio[k];
      ++count;
    }
  f.criticalStressRatio = sum / count;
  f.finalPlatenTilt_rad =
      finalPlatenTilt(c, c.axialStrain.front(), s.axialStrain.back(), o.criticalFraction);
  f.radiusBulging = c.finalRadius.size() >= 2 ? radiusBulging(c.finalRadius)
                                              : std::numeric_limits<double>::quiet_NaN();
  f.medianGrainRotation_rad = c.grainRotation_rad.empty() ? std::numeric_limits<double>::quiet_NaN()
                                                          : quantile(c.grainRotation_rad, 0.5);
  // E50 on the raw curve: smoothing over the window would blunt the first steep rise. Half the
  // (smoothed) peak deviator, reached first at the strain interpolated between raw points.
  const double qPeak = *std::max_element(s.q_Pa.begin(), s.q_Pa.end()), half = 0.5 * qPeak;
  const double q0 = c.q_Pa.front();
  double strain = 0.0;
  for (std::size_t i = 1; i < c.size(); ++i)
    if (c.q_Pa[i] >= half) {
      const double t = (half - c.q_Pa[i - 1]) / (c.q_Pa[i] - c.q_Pa[i - 1]);
      strain = c.axialStrain[i - 1] + t * (c.axialStrain[i] - c.axialStrain[i - 1]);
      break;
    }
  const double rise = strain - c.axialStrain.front();
  f.initialStiffness_Pa = rise > 0 ? (half - q0) / rise : 0.0;
  return f;
}

CurveFeatures featureNoise(const TriaxialCurves& c, const FeatureOptions& o, int samples,
                           uint32_t seed) {
  checkCurves(c, "curves");
  const SmoothedCurves s = smoothCurves(c, o);
  // Residuals about the smoothed curves at the raw points (in the fitted range).
  const double end = s.axialStrain.back();
  std::size_t n = 0;
  while (n < c.size() && c.axialStrain[n] <= end) ++n;
  TriaxialCurves smooth;
  smooth.axialStrain.assign(c.axialStrain.begin(), c.axialStrain.begin() + long(n));
  smooth.finalRadius = c.finalRadius;  // one profile: no scatter of its own here
  const bool tilt = !s.platenTilt_rad.empty();
  std::vector<std::array<double, 4>> residual(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double e = c.axialStrain[i];
    const double r = interpolateCurve(s.axialStrain, s.stressRatio, e);
    const double v = interpolateCurve(s.axialStrain, s.volumetricStrain, e);
    const double q = interpolateCurve(s.axialStrain, s.q_Pa, e);
    smooth.stressRatio.push_back(r);
    smooth.volumetricStrain.push_back(v);
    smooth.q_Pa.push_back(q);
    smooth.p_Pa.push_back(c.p_Pa[i]);
    const double a = tilt ? interpolateCurve(s.axialStrain, s.platenTilt_rad, e) : 0.0;
    if (tilt) smooth.platenTilt_rad.push_back(a);
    residual[i] = {c.stressRatio[i] - r, c.volumetricStrain[i] - v, c.q_Pa[i] - q,
                   tilt ? c.platenTilt_rad[i] - a : 0.0};
  }
  // Blocks as long as the smoothing window keep the residuals' correlation along the curve.
  const double spacing = (smooth.axialStrain.back() - smooth.axialStrain.front()) / double(n);
  const std::size_t block =
      std::clamp(std::size_t(o.smoothingWindow / std::max(spacing, 1e-12)), std::size_t(1), n);
  std::mt19937 rng(seed);
  std::uniform_int_distribution<std::size_t> pick(0, n - block);
  CurveFeatures mean, square;
  for (int b = 0; b < samples; ++b) {
    TriaxialCurves t = smooth;
    // The grains tracked are a sample of the specimen's: resampled with replacement.
    if (!c.grainRotation_rad.empty()) {
      std::uniform_int_distribution<std::size_t> grain(0, c.grainRotation_rad.size() - 1);
      for (std::size_t g = 0; g < c.grainRotation_rad.size(); ++g)
        t.grainRotation_rad.push_back(c.grainRotation_rad[grain(rng)]);
    }
    for (std::size_t i = 0; i < n; i += block) {
      const std::size_t from = pick(rng);
      for (std::size_t j = 0; j < block && i + j < n; ++j) {
        t.stressRatio[i + j] += residual[from + j][0];
        t.volumetricStrain[i + j] += residual[from + j][1];
        t.q_Pa[i + j] += residual[from + j][2];
        if (tilt) t.platenTilt_rad[i + j] += residual[from + j][3];
      }
    }
    const CurveFeatures f = curveFeatures(t, o);
    for (int k = 0; k < CurveFeatures::kCount; ++k) {
      mean[k] += f[k] / samples;
      square[k] += f[k] * f[k] / samples;
    }
  }
  CurveFeatures sd;
  for (int k = 0; k < CurveFeatures::kCount; ++k)
    sd[k] = std::sqrt(std::max(0.0, square[k] - mean[k] * mean[k]) * samples /
                      std::max(1, samples - 1));
  return sd;
}

}  // namespace avatar
