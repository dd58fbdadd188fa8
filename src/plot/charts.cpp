#include "avatar/dem/plot/charts.h"

#include "avatar/dem/plot/colormap.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace avatar::plot {

namespace {

using Range = std::pair<double, double>;

constexpr Rgb kBlack{0, 0, 0};
constexpr Rgb kWhite{255, 255, 255};
constexpr Rgb kGrid{225, 225, 225};
constexpr Rgb kAxisGrey{150, 150, 150};
constexpr Rgb kNoData{205, 205, 205};
constexpr Rgb kWedge{31, 119, 180};
constexpr int kTitleScale = 3;
constexpr int kTextScale = 2;  // tick labels, axis labels, legend
constexpr int kTickLength = 6;
constexpr int kOuterMargin = 12;
constexpr int kGap = 8;
constexpr double kDataLineWidth = 2.5;
constexpr double kPi = 3.14159265358979323846;

// Text boxes include the descender rows; centring on the cap height looks centred.
int capHeight(int scale) { return 7 * scale; }

// Scale 3 when the title fits the canvas, smaller otherwise: a shrunk title beats a cut one.
int titleScale(const std::string& title, int width) {
  int scale = kTitleScale;
  while (scale > 1 && textWidthPx(title, scale) > width - 2 * kOuterMargin) --scale;
  return scale;
}

int titleBand(const std::string& title, int width) {
  return title.empty() ? 2 * kOuterMargin
                       : kOuterMargin + textHeightPx(titleScale(title, width)) + kGap;
}

void drawTitle(Image& image, const std::string& title, int centreX) {
  if (title.empty()) return;
  const int scale = titleScale(title, image.width());
  const int w = textWidthPx(title, scale);
  // Centred over the plot, but never pushed off the canvas.
  const int left =
      std::max(kOuterMargin, std::min(centreX - w / 2, image.width() - w - kOuterMargin));
  drawText(image, left, kOuterMargin, title, kBlack, scale);
}

std::string printf1(const char* format, int precision, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, precision, value);
  return buffer;
}

// "1.0e+05" -> "1e+05", "1.50e+05" -> "1.5e+05": the step already says what is resolved.
std::string trimMantissa(std::string text) {
  const std::size_t e = text.find('e');
  const std::size_t dot = text.find('.');
  if (e == std::string::npos || dot == std::string::npos || dot > e) return text;
  std::size_t end = e;
  while (end > dot + 1 && text[end - 1] == '0') --end;
  if (end == dot + 1) end = dot;
  return text.erase(end, e - end);
}

// An ordered, finite, non-empty interval (a single value gets a small neighbourhood).
Range sanitise(Range r) {
  if (!std::isfinite(r.first) || !std::isfinite(r.second)) return {0.0, 1.0};
  if (r.first > r.second) std::swap(r.first, r.second);
  if (r.first == r.second) {
    const double half = r.first != 0.0 ? 0.05 * std::abs(r.first) : 0.5;
    return {r.first - half, r.second + half};
  }
  return r;
}

Range padded(const std::optional<Range>& dataRange) {
  if (!dataRange) return {0.0, 1.0};
  const Range r = sanitise(*dataRange);
  const double pad = 0.05 * (r.second - r.first);
  return {r.first - pad, r.second + pad};
}

void extend(std::optional<Range>& range, double v) {
  if (!std::isfinite(v)) return;
  if (!range) {
    range = Range{v, v};
  } else {
    range->first = std::min(range->first, v);
    range->second = std::max(range->second, v);
  }
}

int maxTextWidth(const std::vector<std::string>& texts, int scale) {
  int w = 0;
  for (const std::string& t : texts) w = std::max(w, textWidthPx(t, scale));
  return w;
}

// Plot area inside margins sized for the tick labels, axis labels, title and (when
// rightReserve > 0) a colour bar.
ChartFrame placeFrame(int width, int height, const std::string& title, const Ticks& xTicks,
                      const Ticks& yTicks, bool hasXLabel, bool hasYLabel, int rightReserve) {
  const int text = textHeightPx(kTextScale);
  ChartFrame f;
  f.top = titleBand(title, width);
  f.left = kOuterMargin + (hasYLabel ? text + kGap : 0) + maxTextWidth(yTicks.labels, kTextScale) +
           kTickLength + kGap;
  const int lastXLabel = xTicks.labels.empty() ? 0 : textWidthPx(xTicks.labels.back(), kTextScale);
  f.right = width - 1 - std::max(2 * kOuterMargin, lastXLabel / 2 + kOuterMargin) - rightReserve;
  f.bottom =
      height - 1 - (kTickLength + kGap + text + (hasXLabel ? kGap + text : 0) + kOuterMargin);
  // Tiny canvases still get a (tiny) plot area rather than an inverted one.
  f.right = std::max(f.right, f.left + 1);
  f.bottom = std::max(f.bottom, f.top + 1);
  return f;
}

void drawAxes(Image& image, const ChartFrame& f, const Ticks& xTicks, const Ticks& yTicks,
              const std::string& xLabel, const std::string& yLabel) {
  const int text = textHeightPx(kTextScale);
  for (std::size_t i = 0; i < xTicks.values.size(); ++i) {
    const int px = static_cast<int>(std::lround(f.toPixelX(xTicks.values[i])));
    if (px < f.left || px > f.right) continue;
    fillRect(image, px, f.bottom, px, f.bottom + kTickLength, kBlack);
    drawText(image, px, f.bottom + kTickLength + kGap, xTicks.labels[i], kBlack, kTextScale,
             TextAlign::Center);
  }
  for (std::size_t i = 0; i < yTicks.values.size(); ++i) {
    const int py = static_cast<int>(std::lround(f.toPixelY(yTicks.values[i])));
    if (py < f.top || py > f.bottom) continue;
    fillRect(image, f.left - kTickLength, py, f.left, py, kBlack);
    drawText(image, f.left - kTickLength - kGap, py - capHeight(kTextScale) / 2, yTicks.labels[i],
             kBlack, kTextScale, TextAlign::Right);
  }
  drawRect(image, f.left, f.top, f.right, f.bottom, kBlack);
  if (!xLabel.empty()) {
    drawText(image, (f.left + f.right) / 2, f.bottom + kTickLength + kGap + text + kGap, xLabel,
             kBlack, kTextScale, TextAlign::Center);
  }
  if (!yLabel.empty()) {
    drawText(image, kOuterMargin, (f.top + f.bottom) / 2, yLabel, kBlack, kTextScale,
             TextAlign::Center, true);
  }
}

// The plot area as its own image, so that data drawn into it are clipped to the axes box;
// `local` maps data onto it. Grid lines go in first so that data cover them.
struct PlotArea {
  Image image;
  ChartFrame local;
};

PlotArea makePlotArea(const ChartFrame& f, const Ticks& xTicks, const Ticks& yTicks,
                      Rgb background) {
  ChartFrame local = f;
  local.left = 0;
  local.top = 0;
  local.right = f.right - f.left;
  local.bottom = f.bottom - f.top;
  PlotArea area{Image(local.right + 1, local.bottom + 1, background), local};
  for (double v : xTicks.values) {
    const double px = std::round(local.toPixelX(v));
    drawLine(area.image, px, 0, px, local.bottom, kGrid);
  }
  for (double v : yTicks.values) {
    const double py = std::round(local.toPixelY(v));
    drawLine(area.image, 0, py, local.right, py, kGrid);
  }
  return area;
}

void blit(Image& target, const Image& source, int left, int top) {
  for (int y = 0; y < source.height(); ++y) {
    for (int x = 0; x < source.width(); ++x) {
      if (target.contains(left + x, top + y)) target.at(left + x, top + y) = source.at(x, y);
    }
  }
}

void drawSeries(Image& image, const ChartFrame& f, const Series& s) {
  const std::size_t n = std::min(s.x.size(), s.y.size());
  const auto finiteAt = [&](std::size_t i) {
    return i < n && std::isfinite(s.x[i]) && std::isfinite(s.y[i]);
  };
  for (std::size_t i = 0; i < n; ++i) {
    if (!finiteAt(i)) continue;
    const double px = f.toPixelX(s.x[i]);
    const double py = f.toPixelY(s.y[i]);
    if (finiteAt(i + 1)) {
      drawLine(image, px, py, f.toPixelX(s.x[i + 1]), f.toPixelY(s.y[i + 1]), s.color,
               kDataLineWidth);
    } else if (i == 0 || !finiteAt(i - 1)) {
      // A point with no finite neighbour would otherwise vanish.
      fillCircle(image, px, py, kDataLineWidth, s.color);
    }
  }
  if (!s.markers) return;
  for (std::size_t i = 0; i < n; ++i) {
    if (finiteAt(i)) fillCircle(image, f.toPixelX(s.x[i]), f.toPixelY(s.y[i]), 4.0, s.color);
  }
}

void drawLegend(Image& image, const ChartFrame& f, const std::vector<Series>& series) {
  std::vector<const Series*> entries;
  for (const Series& s : series) {
    if (!s.label.empty()) entries.push_back(&s);
  }
  if (entries.empty()) return;
  const int text = textHeightPx(kTextScale);
  const int rowHeight = text + kGap;
  const int sample = 36;
  int labelWidth = 0;
  for (const Series* s : entries)
    labelWidth = std::max(labelWidth, textWidthPx(s->label, kTextScale));
  const int x0 = f.left + 12;
  const int y0 = f.top + 12;
  const int x1 = x0 + kGap + sample + kGap + labelWidth + kGap;
  const int y1 = y0 + kGap / 2 + rowHeight * static_cast<int>(entries.size());
  fillRect(image, x0, y0, x1, y1, kWhite);
  drawRect(image, x0, y0, x1, y1, kAxisGrey);
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const int top = y0 + kGap / 2 + rowHeight * static_cast<int>(i) + kGap / 2;
    const double mid = top + capHeight(kTextScale) / 2.0;
    drawLine(image, x0 + kGap, mid, x0 + kGap + sample, mid, entries[i]->color, kDataLineWidth);
    if (entries[i]->markers)
      fillCircle(image, x0 + kGap + sample / 2.0, mid, 4.0, entries[i]->color);
    drawText(image, x0 + kGap + sample + kGap, top, entries[i]->label, kBlack, kTextScale);
  }
}

// Colour bar: gradient, outline, min / mid / max labels and the quantity's name (vertical).
struct ColorBar {
  Range range;
  std::vector<std::string> labels;  // bottom, middle, top
  std::string name;
  Rgb (*colormap)(double);
};

ColorBar makeColorBar(Range range, std::string name, Rgb (*colormap)(double)) {
  const double mid = 0.5 * (range.first + range.second);
  // Rounding leaves the middle of a symmetric range at +-1e-17; it should read 0.
  return {range,
          {formatValue(range.first),
           formatValue(std::abs(mid) < 1e-12 * (range.second - range.first) ? 0.0 : mid),
           formatValue(range.second)},
          std::move(name),
          colormap};
}

constexpr int kBarGap = 24;
constexpr int kBarWidth = 22;

// Horizontal room the colour bar needs to the right of the plot.
int colorBarReserve(const ColorBar& bar) {
  return kBarGap + kBarWidth + kTickLength + kGap + maxTextWidth(bar.labels, kTextScale) +
         (bar.name.empty() ? 0 : kGap + kGap + textHeightPx(kTextScale));
}

void drawColorBar(Image& image, const ColorBar& bar, int x0, int top, int bottom) {
  const int x1 = x0 + kBarWidth - 1;
  for (int y = top; y <= bottom; ++y) {
    fillRect(image, x0, y, x1, y, bar.colormap(static_cast<double>(bottom - y) / (bottom - top)));
  }
  drawRect(image, x0, top, x1, bottom, kBlack);
  const int ticks[3] = {bottom, (top + bottom) / 2, top};
  for (int i = 0; i < 3; ++i) {
    fillRect(image, x1, ticks[i], x1 + kTickLength, ticks[i], kBlack);
    drawText(image, x1 + kTickLength + kGap, ticks[i] - capHeight(kTextScale) / 2, bar.labels[i],
             kBlack, kTextScale);
  }
  if (!bar.name.empty()) {
    const int x = x1 + kTickLength + kGap + maxTextWidth(bar.labels, kTextScale) + 2 * kGap;
    drawText(image, x, (top + bottom) / 2, bar.name, kBlack, kTextScale, TextAlign::Center, true);
  }
}

struct ScatterLayout {
  ChartFrame frame;
  ColorBar bar;
};

ColorBar scatterColorBar(const ScatterMap& map) {
  Rgb (*colormap)(double) = map.divergingColors ? diverging : viridis;
  if (map.valueRange) return makeColorBar(sanitise(*map.valueRange), map.colorLabel, colormap);
  std::optional<Range> values;
  for (double v : map.value) extend(values, v);
  if (!values) return makeColorBar({0.0, 1.0}, map.colorLabel, colormap);
  if (map.divergingColors) {
    // Symmetric about zero, so that white means zero.
    const double m = std::max(std::abs(values->first), std::abs(values->second));
    return makeColorBar(sanitise({-m, m}), map.colorLabel, colormap);
  }
  return makeColorBar(sanitise(*values), map.colorLabel, colormap);
}

// Widens the shorter data range so that a data unit spans the same pixels in x and y.
void equaliseAspect(Range& x, Range& y, const ChartFrame& f) {
  const double w = f.right - f.left;
  const double h = f.bottom - f.top;
  const double unitsPerPixel = std::max((x.second - x.first) / w, (y.second - y.first) / h);
  const double cx = 0.5 * (x.first + x.second);
  const double cy = 0.5 * (y.first + y.second);
  x = {cx - 0.5 * unitsPerPixel * w, cx + 0.5 * unitsPerPixel * w};
  y = {cy - 0.5 * unitsPerPixel * h, cy + 0.5 * unitsPerPixel * h};
}

ScatterLayout scatterLayout(const ScatterMap& map, int width, int height) {
  std::optional<Range> xData, yData;
  const std::size_t n = std::min({map.x.size(), map.y.size(), map.value.size()});
  for (std::size_t i = 0; i < n; ++i) {
    if (std::isfinite(map.x[i]) && std::isfinite(map.y[i]) && std::isfinite(map.value[i])) {
      extend(xData, map.x[i]);
      extend(yData, map.y[i]);
    }
  }
  const ColorBar bar = scatterColorBar(map);
  const Range xBase = padded(xData);
  const Range yBase = padded(yData);
  Range x = xBase;
  Range y = yBase;
  ChartFrame f;
  // Tick labels set the margins, which set the aspect, which moves the ticks: two rounds settle.
  for (int round = 0; round < (map.equalAspect ? 3 : 1); ++round) {
    f = placeFrame(width, height, map.title, niceTicks(x.first, x.second),
                   niceTicks(y.first, y.second), !map.xLabel.empty(), !map.yLabel.empty(),
                   colorBarReserve(bar));
    if (!map.equalAspect) break;
    x = xBase;
    y = yBase;
    equaliseAspect(x, y, f);
  }
  f.xMin = x.first;
  f.xMax = x.second;
  f.yMin = y.first;
  f.yMax = y.second;
  return {f, bar};
}

}  // namespace

Ticks niceTicks(double lo, double hi) {
  Range r = sanitise({lo, hi});
  if (!std::isfinite(r.second - r.first)) r = {0.0, 1.0};
  const double span = r.second - r.first;
  const int magnitude = static_cast<int>(std::floor(std::log10(span)));
  double step = span;
  // Tick indices as doubles: far from zero, lo / step can exceed any integer type.
  double first = 0.0;
  double last = 0.0;
  double bestScore = 1e300;
  for (int e = magnitude - 2; e <= magnitude + 1; ++e) {
    for (double m : {1.0, 2.0, 5.0}) {
      const double s = m * std::pow(10.0, e);
      const double a = std::ceil(r.first / s - 1e-9);
      const double b = std::floor(r.second / s + 1e-9);
      const double count = b - a + 1.0;
      // Prefer 5 to 8 ticks, 6 most.
      const double score = std::abs(count - 6.0) + (count >= 5.0 && count <= 8.0 ? 0.0 : 100.0);
      if (score < bestScore) {
        bestScore = score;
        step = s;
        first = a;
        last = b;
      }
    }
  }
  Ticks t;
  double maxAbs = 0.0;
  for (double k = first; k <= last; k += 1.0) {
    t.values.push_back(k == 0.0 ? 0.0 : k * step);
    maxAbs = std::max(maxAbs, std::abs(t.values.back()));
  }
  const int stepExponent = static_cast<int>(std::floor(std::log10(step) + 1e-9));
  const bool scientific = maxAbs >= 1e5 || maxAbs < 1e-3;
  for (double v : t.values) {
    if (v == 0.0) {
      t.labels.push_back(scientific ? "0" : printf1("%.*f", std::max(0, -stepExponent), 0.0));
    } else if (scientific) {
      // As many mantissa digits as the step resolves: 1e+05, 1.5e+05.
      const int exponent = static_cast<int>(std::floor(std::log10(std::abs(v)) + 1e-9));
      t.labels.push_back(trimMantissa(printf1("%.*e", std::max(0, exponent - stepExponent), v)));
    } else {
      t.labels.push_back(printf1("%.*f", std::max(0, -stepExponent), v));
    }
  }
  return t;
}

std::string formatValue(double value) {
  if (value == 0.0) return "0";
  return printf1("%.*g", 3, value);
}

double ChartFrame::toPixelX(double x) const {
  return left + (x - xMin) / (xMax - xMin) * (right - left);
}

double ChartFrame::toPixelY(double y) const {
  return bottom - (y - yMin) / (yMax - yMin) * (bottom - top);
}

ChartFrame lineChartFrame(const LineChart& chart, int width, int height) {
  std::optional<Range> xData, yData;
  for (const Series& s : chart.series) {
    for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
      if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) {
        extend(xData, s.x[i]);
        extend(yData, s.y[i]);
      }
    }
  }
  const Range x = chart.xRange ? sanitise(*chart.xRange) : padded(xData);
  const Range y = chart.yRange ? sanitise(*chart.yRange) : padded(yData);
  ChartFrame f =
      placeFrame(width, height, chart.title, niceTicks(x.first, x.second),
                 niceTicks(y.first, y.second), !chart.xLabel.empty(), !chart.yLabel.empty(), 0);
  f.xMin = x.first;
  f.xMax = x.second;
  f.yMin = y.first;
  f.yMax = y.second;
  return f;
}

Image renderLineChart(const LineChart& chart, int width, int height) {
  Image image(width, height);
  const ChartFrame f = lineChartFrame(chart, width, height);
  const Ticks xTicks = niceTicks(f.xMin, f.xMax);
  const Ticks yTicks = niceTicks(f.yMin, f.yMax);
  PlotArea area = makePlotArea(f, xTicks, yTicks, kWhite);
  for (const Series& s : chart.series) drawSeries(area.image, area.local, s);
  blit(image, area.image, f.left, f.top);
  drawAxes(image, f, xTicks, yTicks, chart.xLabel, chart.yLabel);
  drawLegend(image, f, chart.series);
  drawTitle(image, chart.title, (f.left + f.right) / 2);
  return image;
}

ChartFrame scatterMapFrame(const ScatterMap& map, int width, int height) {
  return scatterLayout(map, width, height).frame;
}

Image renderScatterMap(const ScatterMap& map, int width, int height) {
  Image image(width, height);
  const ScatterLayout layout = scatterLayout(map, width, height);
  const ChartFrame& f = layout.frame;
  const Ticks xTicks = niceTicks(f.xMin, f.xMax);
  const Ticks yTicks = niceTicks(f.yMin, f.yMax);
  PlotArea area = makePlotArea(f, xTicks, yTicks, kWhite);
  const std::size_t n = std::min({map.x.size(), map.y.size(), map.value.size()});
  const auto [lo, hi] = layout.bar.range;
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(map.x[i]) || !std::isfinite(map.y[i]) || !std::isfinite(map.value[i])) {
      continue;
    }
    fillCircle(area.image, area.local.toPixelX(map.x[i]), area.local.toPixelY(map.y[i]),
               map.markerRadiusPx, layout.bar.colormap(normalise(map.value[i], lo, hi)));
  }
  blit(image, area.image, f.left, f.top);
  drawAxes(image, f, xTicks, yTicks, map.xLabel, map.yLabel);
  drawColorBar(image, layout.bar, f.right + kBarGap, f.top, f.bottom);
  drawTitle(image, map.title, (f.left + f.right) / 2);
  return image;
}

Image renderDiskMap(const DiskMap& map, int size) {
  Image image(size, size);
  const auto sample = [&](double u, double v) {
    return map.valueAt ? map.valueAt(u, v) : std::nan("");
  };
  // The colour bar's width depends on its labels, hence on the value range; a coarse sampling
  // gives the range for the layout, the pixels then give the exact one.
  std::optional<Range> coarse;
  if (map.valueRange) {
    coarse = sanitise(*map.valueRange);
  } else {
    constexpr int kCoarse = 64;
    for (int j = 0; j <= kCoarse; ++j) {
      for (int i = 0; i <= kCoarse; ++i) {
        const double u = 2.0 * i / kCoarse - 1.0;
        const double v = 2.0 * j / kCoarse - 1.0;
        if (u * u + v * v <= 1.0) extend(coarse, sample(u, v));
      }
    }
  }
  const ColorBar layoutBar =
      makeColorBar(coarse ? sanitise(*coarse) : Range{0.0, 1.0}, map.colorLabel, viridis);
  // Room around the disk for annotations at or just beyond the rim.
  const int margin = 3 * kOuterMargin;
  const int top = titleBand(map.title, size) + kOuterMargin;
  const int availableWidth = size - margin - colorBarReserve(layoutBar) - kOuterMargin;
  const int availableHeight = size - top - margin;
  const double radius = std::max(8.0, std::min(availableWidth - margin, availableHeight) / 2.0);
  const double cx = margin + radius;
  const double cy = top + availableHeight / 2.0;

  const int x0 = static_cast<int>(std::floor(cx - radius));
  const int y0 = static_cast<int>(std::floor(cy - radius));
  const int span = static_cast<int>(std::ceil(2 * radius)) + 1;
  std::vector<double> values(static_cast<std::size_t>(span) * span, std::nan(""));
  std::optional<Range> exact;
  for (int j = 0; j < span; ++j) {
    for (int i = 0; i < span; ++i) {
      const double u = (x0 + i - cx) / radius;
      const double v = (cy - (y0 + j)) / radius;
      if (u * u + v * v > 1.0) continue;
      double& value = values[static_cast<std::size_t>(j) * span + i];
      value = sample(u, v);
      extend(exact, value);
    }
  }
  const ColorBar bar = map.valueRange ? layoutBar
                                      : makeColorBar(exact ? sanitise(*exact) : Range{0.0, 1.0},
                                                     map.colorLabel, viridis);
  for (int j = 0; j < span; ++j) {
    for (int i = 0; i < span; ++i) {
      const double u = (x0 + i - cx) / radius;
      const double v = (cy - (y0 + j)) / radius;
      if (u * u + v * v > 1.0 || !image.contains(x0 + i, y0 + j)) continue;
      const double value = values[static_cast<std::size_t>(j) * span + i];
      image.at(x0 + i, y0 + j) = std::isfinite(value)
                                     ? viridis(normalise(value, bar.range.first, bar.range.second))
                                     : kNoData;
    }
  }
  drawCircle(image, cx, cy, radius, kBlack, 2.0);
  for (const auto& [label, uv] : map.annotations) {
    const int px = static_cast<int>(std::lround(cx + uv.first * radius));
    const int py = static_cast<int>(std::lround(cy - uv.second * radius));
    drawTextWithHalo(image, px, py - capHeight(kTextScale) / 2, label, kBlack, kWhite, kTextScale,
                     TextAlign::Center);
  }
  const int barLeft = static_cast<int>(cx + radius) + margin;
  drawColorBar(image, bar, barLeft, static_cast<int>(cy - radius), static_cast<int>(cy + radius));
  drawTitle(image, map.title, static_cast<int>(cx));
  return image;
}

Image renderPolarRose(const PolarRose& rose, int size) {
  Image image(size, size);
  const int text = textHeightPx(kTextScale);
  const int top = titleBand(rose.title, size);
  // Axis-end labels sit outside the circle: room on the right for label0, above for label90.
  const int marginX =
      std::max(2 * kOuterMargin, textWidthPx(rose.axisLabel0, kTextScale) + 2 * kGap);
  const int marginY = text + 2 * kGap;
  const double radius =
      std::max(8.0, std::min(size - 2.0 * marginX, size - top - 2.0 * marginY) / 2.0);
  const double cx = size / 2.0;
  const double cy = top + (size - top) / 2.0;

  double maxValue = 0.0;
  for (double v : rose.sectorValues) {
    if (std::isfinite(v)) maxValue = std::max(maxValue, v);
  }
  // Reference circles: the 1-2-5 step that puts 2 to 4 of them inside the largest wedge.
  double step = 0.0;
  int circles = 0;
  if (maxValue > 0.0) {
    const int magnitude = static_cast<int>(std::floor(std::log10(maxValue)));
    int bestScore = 1 << 30;
    for (int e = magnitude - 2; e <= magnitude + 1; ++e) {
      for (double m : {1.0, 2.0, 5.0}) {
        const double s = m * std::pow(10.0, e);
        const int count = static_cast<int>(std::floor(maxValue / s + 1e-9));
        const int score = std::abs(count - 3) + (count >= 2 && count <= 4 ? 0 : 100);
        if (score < bestScore) {
          bestScore = score;
          step = s;
          circles = count;
        }
      }
    }
  }
  const double scale = maxValue > 0.0 ? radius / maxValue : 0.0;

  drawLine(image, cx - radius, cy, cx + radius, cy, kAxisGrey);
  drawLine(image, cx, cy - radius, cx, cy + radius, kAxisGrey);
  const std::size_t n = rose.sectorValues.size();
  for (std::size_t i = 0; i < n; ++i) {
    const double v = rose.sectorValues[i];
    if (!(v > 0.0) || !std::isfinite(v)) continue;
    const double a0 = 2.0 * kPi * i / n;
    const double a1 = 2.0 * kPi * (i + 1) / n;
    const int arcSteps = std::max(2, static_cast<int>(std::ceil((a1 - a0) / (kPi / 180.0))));
    std::vector<std::pair<double, double>> wedge = {{cx, cy}};
    for (int k = 0; k <= arcSteps; ++k) {
      const double a = a0 + (a1 - a0) * k / arcSteps;
      wedge.emplace_back(cx + v * scale * std::cos(a), cy - v * scale * std::sin(a));
    }
    fillPolygon(image, wedge, kWedge);
    // White spokes keep neighbouring wedges of similar length apart.
    for (double a : {a0, a1}) {
      drawLine(image, cx, cy, cx + v * scale * std::cos(a), cy - v * scale * std::sin(a), kWhite,
               1.0);
    }
  }
  for (int k = 1; k <= circles; ++k) {
    const double r = k * step * scale;
    drawCircle(image, cx, cy, r, kAxisGrey, 1.0);
    // Labels along a 60-degree ray, where they rarely collide with the axis labels.
    const double a = kPi / 3.0;
    drawTextWithHalo(image, static_cast<int>(cx + r * std::cos(a)) + 4,
                     static_cast<int>(cy - r * std::sin(a)) - text, formatValue(k * step), kBlack,
                     kWhite, kTextScale);
  }
  if (!rose.axisLabel0.empty()) {
    drawText(image, static_cast<int>(cx + radius) + kGap,
             static_cast<int>(cy) - capHeight(kTextScale) / 2, rose.axisLabel0, kBlack, kTextScale);
  }
  if (!rose.axisLabel90.empty()) {
    drawText(image, static_cast<int>(cx), static_cast<int>(cy - radius) - kGap - text,
             rose.axisLabel90, kBlack, kTextScale, TextAlign::Center);
  }
  drawTitle(image, rose.title, static_cast<int>(cx));
  return image;
}

}  // namespace avatar::plot
