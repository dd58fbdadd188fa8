#include "avatar/dem/diagnose/diagnosis_figures.h"

#include "avatar/dem/diagnose/observations.h"
#include "avatar/dem/plot/charts.h"
#include "avatar/dem/plot/png_writer.h"

#include <algorithm>
#include <cmath>
#include <functional>

namespace avatar {
namespace {

// One quantity of a test's curves as (x, y), empty where the curves lack it.
using Quantity =
    std::function<void(const TriaxialCurves&, std::vector<double>& x, std::vector<double>& y)>;

void strainCurve(const TriaxialCurves& c, const std::vector<double>& values, double scale,
                 std::vector<double>& x, std::vector<double>& y) {
  if (values.size() != c.size()) return;
  for (std::size_t i = 0; i < c.size(); ++i) {
    x.push_back(100 * c.axialStrain[i]);
    y.push_back(scale * values[i]);
  }
}

}  // namespace

void writeDiagnosisFigures(const std::string& dir, const std::vector<MeasuredTest>& tests,
                           const Diagnosis& d) {
  // The candidate shown beside the baseline: the cause, else the one with the largest gain.
  const ModelFit* extended = nullptr;
  for (const ModelFit& f : d.candidates)
    if (!f.predicted.empty() && std::isfinite(f.predictionError) &&
        (f.id == d.cause || (!extended && d.cause != f.id) ||
         (extended && extended->id != d.cause && f.gain > extended->gain)))
      extended = &f;
  struct Figure {
    const char* file;
    const char* title;
    const char* xLabel;
    const char* yLabel;
    Quantity quantity;
    /// Drawn for a test whose measured curves pass (the observations: those that have them).
    std::function<bool(const TriaxialCurves&)> shownFor;
  };
  const auto always = [](const TriaxialCurves&) { return true; };
  const Figure figures[] = {
      {"stress_ratio", "stress ratio", "axial strain (%)", "sigma1 / sigma3",
       [](const TriaxialCurves& c, auto& x, auto& y) { strainCurve(c, c.stressRatio, 1, x, y); },
       always},
      {"volumetric_strain", "volumetric strain", "axial strain (%)",
       "volumetric strain (%, + dilation)",
       [](const TriaxialCurves& c, auto& x, auto& y) {
         strainCurve(c, c.volumetricStrain, 100, x, y);
       },
       always},
      {"platen_tilt", "platen tilt", "axial strain (%)", "platen tilt (degrees)",
       [](const TriaxialCurves& c, auto& x, auto& y) {
         // A simulation without a tilting platen shows none: level throughout.
         if (c.platenTilt_rad.empty())
           strainCurve(c, std::vector<double>(c.size(), 0.0), 1, x, y);
         else
           strainCurve(c, c.platenTilt_rad, 180 / M_PI, x, y);
       },
       [](const TriaxialCurves& c) { return !c.platenTilt_rad.empty(); }},
      {"radius_profile", "final radius profile", "radius / mean radius",
       "height (fraction of the specimen's)",
       [](const TriaxialCurves& c, auto& x, auto& y) {
         std::vector<double> r = normalisedProfile(c.finalRadius, 41);
         if (r.empty()) r.assign(41, 1.0);  // uniform
         for (std::size_t k = 0; k < r.size(); ++k) {
           x.push_back(r[k]);
           y.push_back(double(k) / double(r.size() - 1));
         }
       },
       [](const TriaxialCurves& c) { return c.finalRadius.size() > 0; }},
      {"grain_rotations", "grain rotations over the test", "rotation (degrees)",
       "fraction of the grains",
       [](const TriaxialCurves& c, auto& x, auto& y) {
         std::vector<double> sorted = c.grainRotation_rad;
         std::sort(sorted.begin(), sorted.end());
         for (std::size_t k = 0; k < sorted.size(); ++k) {
           x.push_back(sorted[k] * 180 / M_PI);
           y.push_back(double(k + 1) / double(sorted.size()));
         }
       },
       [](const TriaxialCurves& c) { return !c.grainRotation_rad.empty(); }},
  };
  for (std::size_t t = 0; t < tests.size(); ++t)
    for (const Figure& figure : figures) {
      const TriaxialCurves& measured = tests[t].curves;
      if (!figure.shownFor(measured)) continue;
      plot::LineChart chart;
      chart.title = tests[t].id + ": " + figure.title;
      chart.xLabel = figure.xLabel;
      chart.yLabel = figure.yLabel;
      auto add = [&](const TriaxialCurves& c, plot::Rgb color, const std::string& label) {
        plot::Series s;
        figure.quantity(c, s.x, s.y);
        s.color = color;
        s.label = label;
        chart.series.push_back(s);
      };
      add(measured, {0, 0, 0}, "measured");
      if (t < d.baseline.predicted.size()) add(d.baseline.predicted[t], {31, 119, 180}, "baseline");
      if (extended && t < extended->predicted.size())
        add(extended->predicted[t], {214, 39, 40}, extended->id);
      plot::writePng(dir + "/" + tests[t].id + "_" + figure.file + ".png",
                     plot::renderLineChart(chart));
    }
}

}  // namespace avatar
