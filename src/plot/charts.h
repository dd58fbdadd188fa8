// Publication-style figures rendered straight to an Image: line charts, scatter maps coloured by
// a value, hemisphere (disk) maps and polar rose diagrams. White background, black axes box,
// 1-2-5 tick steps, legend and colour bars; non-finite data are skipped rather than plotted.
#pragma once

#include "avatar/dem/plot/raster.h"

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace avatar::plot {

/// Tick values at multiples of 1, 2 or 5 x 10^k inside [lo, hi] (about 5 to 8 of them), and
/// their labels: fixed decimals matching the step, or 1.5e+05 style for very large or small
/// magnitudes.
struct Ticks {
  std::vector<double> values;
  std::vector<std::string> labels;
};
Ticks niceTicks(double lo, double hi);

/// A value in at most 3 significant digits (colour-bar ends, reference circles).
std::string formatValue(double value);

/// Where a chart's plot area lies in the image (pixels, inclusive) and the data range it shows.
struct ChartFrame {
  int left = 0, top = 0, right = 0, bottom = 0;
  double xMin = 0, xMax = 1, yMin = 0, yMax = 1;
  double toPixelX(double x) const;
  double toPixelY(double y) const;
};

struct Series {
  std::vector<double> x, y;
  Rgb color{31, 119, 180};
  std::string label;  ///< empty: not in the legend
  bool markers = false;
};

struct LineChart {
  std::string title, xLabel, yLabel;
  std::vector<Series> series;
  std::optional<std::pair<double, double>> xRange, yRange;  ///< default: data range + 5%
};

/// The frame renderLineChart draws into (for placing annotations, and for tests).
ChartFrame lineChartFrame(const LineChart& chart, int width = 900, int height = 650);
/// Series as lines (width 2.5 px, broken at non-finite points), optional markers, legend in the
/// top-left corner of the plot when any series has a label.
Image renderLineChart(const LineChart& chart, int width = 900, int height = 650);

struct ScatterMap {
  std::string title, xLabel, yLabel, colorLabel;
  std::vector<double> x, y, value;
  std::optional<std::pair<double, double>> valueRange;  ///< default: min and max of value
  double markerRadiusPx = 3;
  bool equalAspect = true;       ///< one data unit is as long in x as in y
  bool divergingColors = false;  ///< blue-white-red instead of viridis (signed values)
};

ChartFrame scatterMapFrame(const ScatterMap& map, int width = 900, int height = 750);
/// One disk per point coloured by its value; colour bar on the right.
Image renderScatterMap(const ScatterMap& map, int width = 900, int height = 750);

struct DiskMap {
  std::string title, colorLabel;
  /// Value at (u, v) in the unit disk (u right, v up); NaN where there are no data.
  std::function<double(double u, double v)> valueAt;
  std::optional<std::pair<double, double>> valueRange;  ///< default: range of sampled values
  std::vector<std::pair<std::string, std::pair<double, double>>> annotations;  ///< text at (u, v)
};

/// A size x size image of the unit disk coloured with viridis (grey where valueAt is NaN),
/// outlined, with a colour bar; the caller chooses the projection (e.g. equal-area Lambert for a
/// hemisphere of directions).
Image renderDiskMap(const DiskMap& map, int size = 700);

struct PolarRose {
  std::string title;
  /// n equal sectors covering [0, 2 pi), counter-clockwise from +x (right); sector i spans
  /// [2 pi i / n, 2 pi (i + 1) / n). Negative and non-finite values draw as empty sectors.
  std::vector<double> sectorValues;
  std::string axisLabel0, axisLabel90;  ///< printed at the +x and +y ends of the axes
};

/// Filled wedges whose radius is proportional to the value, with 2 to 4 concentric reference
/// circles at 1-2-5 multiples, labelled with their values.
Image renderPolarRose(const PolarRose& rose, int size = 700);

}  // namespace avatar::plot
