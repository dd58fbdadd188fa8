#include "avatar/dem/analysis/triaxial_figures.h"

#include "avatar/dem/plot/charts.h"
#include "avatar/dem/plot/png_writer.h"

namespace avatar {

void writeTriaxialCurvePlots(const std::string& dir, const std::vector<TriaxialPoint>& rows,
                             const std::string& title) {
  plot::Series ratio, volume;
  for (const TriaxialPoint& r : rows) {
    ratio.x.push_back(100 * r.axialStrain);
    ratio.y.push_back(r.stressRatio);
    volume.x.push_back(100 * r.axialStrain);
    volume.y.push_back(100 * r.volumetricStrain);
  }
  plot::LineChart a;
  a.title = title;
  a.xLabel = "axial strain (%)";
  a.yLabel = "stress ratio sigma1 / sigma3";
  a.series = {ratio};
  plot::writePng(dir + "/stress_ratio.png", plot::renderLineChart(a));
  plot::LineChart b;
  b.title = title;
  b.xLabel = "axial strain (%)";
  b.yLabel = "volumetric strain (%, + dilation)";
  b.series = {volume};
  plot::writePng(dir + "/volumetric_strain.png", plot::renderLineChart(b));
}

}  // namespace avatar
