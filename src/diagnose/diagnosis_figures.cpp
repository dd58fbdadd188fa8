#include "avatar/dem/diagnose/diagnosis_figures.h"

#include "avatar/dem/plot/charts.h"
#include "avatar/dem/plot/png_writer.h"

#include <cmath>

namespace avatar {

void writeDiagnosisFigures(const std::string& dir, const std::vector<MeasuredTest>& tests,
                           const Diagnosis& d) {
  // The candidate shown beside the baseline: the cause, else the one with the largest gain.
  const ModelFit* extended = nullptr;
  for (const ModelFit& f : d.candidates)
    if (!f.predicted.empty() && std::isfinite(f.predictionError) &&
        (f.id == d.cause || (!extended && d.cause != f.id) ||
         (extended && extended->id != d.cause && f.gain > extended->gain)))
      extended = &f;
  for (std::size_t t = 0; t < tests.size(); ++t) {
    auto series = [&](const TriaxialCurves& c, bool ratio, plot::Rgb color,
                      const std::string& label) {
      plot::Series s;
      for (std::size_t i = 0; i < c.size(); ++i) {
        s.x.push_back(100 * c.axialStrain[i]);
        s.y.push_back(ratio ? c.stressRatio[i] : 100 * c.volumetricStrain[i]);
      }
      s.color = color;
      s.label = label;
      return s;
    };
    for (bool ratio : {true, false}) {
      plot::LineChart chart;
      chart.title = tests[t].id + (ratio ? ": stress ratio" : ": volumetric strain");
      chart.xLabel = "axial strain (%)";
      chart.yLabel = ratio ? "sigma1 / sigma3" : "volumetric strain (%, + dilation)";
      chart.series.push_back(series(tests[t].curves, ratio, {0, 0, 0}, "measured"));
      if (t < d.baseline.predicted.size())
        chart.series.push_back(series(d.baseline.predicted[t], ratio, {31, 119, 180}, "baseline"));
      if (extended && t < extended->predicted.size())
        chart.series.push_back(series(extended->predicted[t], ratio, {214, 39, 40}, extended->id));
      plot::writePng(
          dir + "/" + tests[t].id + (ratio ? "_stress_ratio.png" : "_volumetric_strain.png"),
          plot::renderLineChart(chart));
    }
  }
}

}  // namespace avatar
