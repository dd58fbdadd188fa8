#include "avatar/dem/analysis/triaxial_figures.h"

#include "avatar/dem/plot/charts.h"
#include "avatar/dem/plot/png_writer.h"

namespace avatar {

void writeTriaxialCurvePlots(const std::string& dir, const std::vector<TriaxialPoint>& rows,
                             const std::string& title) {
  auto chartAgainstStrain = [&](const std::string& file, const std::string& yLabel,
                                double (*value)(const TriaxialPoint&)) {
    plot::Series series;
    for (const TriaxialPoint& r : rows) {
      series.x.push_back(100 * r.axialStrain);
      series.y.push_back(value(r));
    }
    plot::LineChart chart;
    chart.title = title;
    chart.xLabel = "axial strain (%)";
    chart.yLabel = yLabel;
    chart.series = {series};
    plot::writePng(dir + "/" + file, plot::renderLineChart(chart));
  };
  chartAgainstStrain("stress_ratio.png", "stress ratio sigma1 / sigma3",
                     [](const TriaxialPoint& r) { return r.stressRatio; });
  chartAgainstStrain("volumetric_strain.png", "volumetric strain (%, + dilation)",
                     [](const TriaxialPoint& r) { return 100 * r.volumetricStrain; });
}

}  // namespace avatar
