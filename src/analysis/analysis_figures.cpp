#include "avatar/dem/analysis/analysis_figures.h"

#include "avatar/dem/plot/charts.h"
#include "avatar/dem/plot/png_writer.h"

#include <cmath>

namespace avatar {
namespace {

constexpr double kDegPerRad = 180.0 / 3.14159265358979323846;

// The band-aligned slice: horizontal axis along the band normal's horizontal part, vertical
// axis the loading direction, through the band's centroid.
struct Slice {
  Eigen::Vector3d origin, across, up, out;
};

Slice bandSlice(const BandPlane& band, const Eigen::Vector3d& axis) {
  Slice s;
  s.origin = band.point_m;
  s.up = axis.normalized();
  s.across = band.normal - band.normal.dot(s.up) * s.up;
  if (s.across.norm() < 1e-6) s.across = Eigen::Vector3d::UnitX() - s.up.x() * s.up;
  s.across.normalize();
  s.out = s.up.cross(s.across);
  return s;
}

void writeMap(const std::string& path, const PairAnalysis& a, const Slice& s, double halfWidth_m,
              const std::string& title, const std::string& colorLabel,
              const std::function<double(const GrainIncrement&)>& value) {
  plot::ScatterMap map;
  map.title = title;
  map.xLabel = "across the band (mm)";
  map.yLabel = "along loading (mm)";
  map.colorLabel = colorLabel;
  for (const GrainIncrement& g : a.increments.grains) {
    const Eigen::Vector3d r = g.position_m - s.origin;
    if (std::abs(r.dot(s.out)) > halfWidth_m || !std::isfinite(value(g))) continue;
    map.x.push_back(1e3 * r.dot(s.across));
    map.y.push_back(1e3 * r.dot(s.up));
    map.value.push_back(value(g));
  }
  if (map.x.empty()) return;
  const int width = 900, height = 750;
  double lo = map.x[0], hi = map.x[0];
  for (double x : map.x) lo = std::min(lo, x), hi = std::max(hi, x);
  map.markerRadiusPx =
      std::clamp(0.45 * 1e3 * a.grainDiameter_m / (hi - lo + 1e-12) * 600, 1.5, 8.0);
  plot::Image image = plot::renderScatterMap(map, width, height);
  // The band's trace on the slice: the line where the plane cuts it.
  const plot::ChartFrame f = plot::scatterMapFrame(map, width, height);
  const double nx = a.referenceBand.normal.dot(s.across), nz = a.referenceBand.normal.dot(s.up);
  if (std::abs(nz) > 1e-9) {
    // The trace z = -nx x / nz (mm), clipped to the plot area.
    const double slope = -nx / nz;
    double x0 = f.xMin, x1 = f.xMax;
    if (std::abs(slope) > 1e-12) {
      const double xa = f.yMin / slope, xb = f.yMax / slope;
      x0 = std::max(x0, std::min(xa, xb));
      x1 = std::min(x1, std::max(xa, xb));
    }
    if (x0 < x1)
      plot::drawLine(image, f.toPixelX(x0), f.toPixelY(slope * x0), f.toPixelX(x1),
                     f.toPixelY(slope * x1), {214, 39, 40}, 1.5);
  }
  plot::writePng(path, image);
}

void writeProfile(const std::string& path, const PairAnalysis& a, const std::vector<double>& y,
                  const std::string& title, const std::string& yLabel) {
  plot::LineChart chart;
  chart.title = title;
  chart.xLabel = "distance from the band plane (D50)";
  chart.yLabel = yLabel;
  plot::Series s;
  for (std::size_t b = 0; b < y.size(); ++b) {
    s.x.push_back(a.profile.distance_m[b] / a.grainDiameter_m);
    s.y.push_back(y[b]);
  }
  s.markers = true;
  chart.series.push_back(s);
  const double half = 0.5 * a.bandThickness_m / a.grainDiameter_m;
  if (half > 0) {
    double top = 0;
    for (double v : y)
      if (std::isfinite(v)) top = std::max(top, v);
    for (double edge : {-half, half})
      chart.series.push_back({{edge, edge},
                              {0.0, top},
                              {150, 150, 150},
                              edge < 0 ? "band width at half height" : "",
                              false});
  }
  plot::writePng(path, plot::renderLineChart(chart));
}

void writeRose(const std::string& path, const RegionStress& r, const EqualAreaHemisphere& bins,
               const Slice& s, const std::string& title) {
  if (r.rose.force_N.empty()) return;  // the region has no volume (a band as wide as the specimen)
  // Forces on the band-aligned slice plane, per unit volume, so band and outside compare.
  plot::PolarRose rose;
  rose.title = title;
  rose.axisLabel0 = "across";
  rose.axisLabel90 = "loading";
  std::vector<Eigen::Vector3d> d;
  std::vector<double> w;
  for (int b = 0; b < bins.bins(); ++b) {
    d.push_back(bins.centre(b));
    w.push_back(r.rose.forcePerVolume_N_m3(b));
  }
  rose.sectorValues = planarRose(d, w, s.across, s.up, 36);
  plot::writePng(path, plot::renderPolarRose(rose));
}

void writeHemisphere(const std::string& path, const RegionStress& r,
                     const EqualAreaHemisphere& bins) {
  plot::DiskMap map;
  map.title = "contact normals per unit volume (upper hemisphere)";
  map.colorLabel = "contacts per mm3 per bin";
  // Lambert azimuthal equal-area projection: r = sqrt(1 - z) on the unit disk.
  map.valueAt = [&](double u, double v) {
    const double rr = u * u + v * v;
    if (rr > 1) return std::numeric_limits<double>::quiet_NaN();
    const double z = 1 - rr, h = std::sqrt(std::max(0.0, 1 - z * z)), rho = std::sqrt(rr);
    const Eigen::Vector3d n =
        rho > 0 ? Eigen::Vector3d(h * u / rho, h * v / rho, z) : Eigen::Vector3d::UnitZ();
    return 1e-9 * r.rose.contactsPerVolume(bins.binOf(n));
  };
  map.annotations = {{"x", {1.05, 0.0}}, {"y", {0.0, 1.05}}, {"z", {0.0, 0.0}}};
  plot::writePng(path, plot::renderDiskMap(map));
}

}  // namespace

void writePairFigures(const std::string& dir, const PairAnalysis& a, const AnalysisOptions& o,
                      const EqualAreaHemisphere& bins, const std::string& title) {
  if (!a.referenceBand.found) return;
  const Slice s = bandSlice(a.referenceBand, o.loadingAxis);
  const double half = 2.0 * a.grainDiameter_m;  // a slice 4 D50 thick (the thesis: 1.4 mm)
  writeMap(dir + "/strain_map.png", a, s, half, "incremental deviatoric strain, " + title, "eps_s",
           [](const GrainIncrement& g) { return g.strainValid ? g.deviatoricStrain : NAN; });
  writeMap(dir + "/rotation_map.png", a, s, half, "incremental rotation, " + title,
           "rotation (deg)",
           [](const GrainIncrement& g) { return g.rotationAngle_rad * kDegPerRad; });
  writeProfile(dir + "/profile_strain.png", a, a.profile.meanStrain,
               "mean incremental deviatoric strain across the band", "eps_s");
  std::vector<double> deg;
  for (double r : a.profile.meanRotation_rad) deg.push_back(r * kDegPerRad);
  writeProfile(dir + "/profile_rotation.png", a, deg, "mean incremental rotation across the band",
               "rotation (deg)");
  if (!a.hasContacts) return;
  writeRose(dir + "/rose_forces_band.png", a.band, bins, s, "forces per unit volume, in the band");
  writeRose(dir + "/rose_forces_outside.png", a.outside, bins, s,
            "forces per unit volume, outside the band");
  writeHemisphere(dir + "/fabric_hemisphere.png", a.specimen, bins);
}

void writeBandInclinationFigure(const std::string& path, const std::vector<PairSummary>& pairs,
                                const std::string& labelName) {
  plot::LineChart chart;
  chart.title = "shear band inclination";
  chart.xLabel = labelName;
  chart.yLabel = "theta (deg)";
  plot::Series strain{{}, {}, {31, 119, 180}, "best-fit plane, strain outliers", true};
  plot::Series rotation{{}, {}, {255, 127, 14}, "best-fit plane, rotation outliers", true};
  plot::Series mc{{}, {}, {44, 160, 44}, "Mohr-Coulomb 45 + phi/2", false};
  plot::Series roscoe{{}, {}, {214, 39, 40}, "Roscoe 45 + psi/2", false};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const PairSummary& p : pairs) {
    for (plot::Series* s : {&strain, &rotation, &mc, &roscoe}) s->x.push_back(p.labelTo);
    strain.y.push_back(p.bandFromStrain.found ? p.bandFromStrain.inclination_deg : nan);
    rotation.y.push_back(p.bandFromRotation.found ? p.bandFromRotation.inclination_deg : nan);
    mc.y.push_back(p.hasContacts && p.bandFromStrain.found ? p.mohrCoulomb_deg : nan);
    roscoe.y.push_back(p.bandFromStrain.found ? p.roscoe_deg : nan);
  }
  chart.series = {strain, rotation, mc, roscoe};
  chart.yRange = std::make_pair(0.0, 90.0);
  plot::writePng(path, plot::renderLineChart(chart));
}

}  // namespace avatar
