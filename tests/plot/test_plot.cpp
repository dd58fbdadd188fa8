// PNG output decodes (with zlib, independently of the writer) to exactly the pixels written and
// fails cleanly; primitives put ink where they claim to; charts map data where the frame says;
// colour maps have the published end colours.
#include "avatar/dem/plot/charts.h"
#include "avatar/dem/plot/colormap.h"
#include "avatar/dem/plot/png_writer.h"
#include "avatar/dem/plot/raster.h"

#include <zlib.h>
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

using namespace avatar::plot;

namespace {

std::uint32_t readBigEndian32(const std::vector<unsigned char>& bytes, std::size_t at) {
  REQUIRE(at + 4 <= bytes.size());
  return (std::uint32_t(bytes[at]) << 24) | (std::uint32_t(bytes[at + 1]) << 16) |
         (std::uint32_t(bytes[at + 2]) << 8) | std::uint32_t(bytes[at + 3]);
}

int paeth(int a, int b, int c) {
  const int p = a + b - c;
  const int pa = std::abs(p - a);
  const int pb = std::abs(p - b);
  const int pc = std::abs(p - c);
  return (pa <= pb && pa <= pc) ? a : (pb <= pc ? b : c);
}

// A minimal PNG reader for 8-bit RGB: checks signature, chunk CRCs and header, undoes all five
// filter types, so the test does not trust the writer's own assumptions.
Image decodePng(const std::vector<unsigned char>& file) {
  const unsigned char signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  REQUIRE(file.size() >= 8);
  REQUIRE(std::equal(signature, signature + 8, file.begin()));
  std::size_t at = 8;
  int width = 0;
  int height = 0;
  bool sawHeader = false;
  bool sawEnd = false;
  std::vector<unsigned char> compressed;
  while (at < file.size()) {
    const std::uint32_t length = readBigEndian32(file, at);
    REQUIRE(at + 12 + length <= file.size());
    const std::string type(file.begin() + at + 4, file.begin() + at + 8);
    const unsigned char* data = file.data() + at + 8;
    const uLong crc = crc32(0L, file.data() + at + 4, length + 4);
    CHECK(crc == readBigEndian32(file, at + 8 + length));
    if (type == "IHDR") {
      REQUIRE(length == 13);
      const std::vector<unsigned char> header(data, data + 13);
      width = static_cast<int>(readBigEndian32(header, 0));
      height = static_cast<int>(readBigEndian32(header, 4));
      CHECK(header[8] == 8);   // bit depth
      CHECK(header[9] == 2);   // colour type RGB
      CHECK(header[10] == 0);  // deflate
      CHECK(header[11] == 0);  // adaptive filtering
      CHECK(header[12] == 0);  // no interlace
      sawHeader = true;
    } else if (type == "IDAT") {
      REQUIRE(sawHeader);
      compressed.insert(compressed.end(), data, data + length);
    } else if (type == "IEND") {
      CHECK(length == 0);
      sawEnd = true;
    }
    at += 12 + length;
  }
  REQUIRE(sawHeader);
  REQUIRE(sawEnd);
  const std::size_t stride = 3 * static_cast<std::size_t>(width);
  std::vector<unsigned char> raw(height * (stride + 1));
  uLongf rawSize = static_cast<uLongf>(raw.size());
  REQUIRE(uncompress(raw.data(), &rawSize, compressed.data(),
                     static_cast<uLong>(compressed.size())) == Z_OK);
  REQUIRE(rawSize == raw.size());
  Image image(width, height);
  std::vector<unsigned char> previous(stride, 0);
  std::vector<unsigned char> row(stride);
  for (int y = 0; y < height; ++y) {
    const unsigned char* line = raw.data() + y * (stride + 1);
    const int filter = line[0];
    REQUIRE(filter <= 4);
    for (std::size_t i = 0; i < stride; ++i) {
      const int a = i >= 3 ? row[i - 3] : 0;
      const int b = previous[i];
      const int c = i >= 3 ? previous[i - 3] : 0;
      const int predictor = filter == 0   ? 0
                            : filter == 1 ? a
                            : filter == 2 ? b
                            : filter == 3 ? (a + b) / 2
                                          : paeth(a, b, c);
      row[i] = static_cast<unsigned char>(line[1 + i] + predictor);
    }
    for (int x = 0; x < width; ++x) image.at(x, y) = {row[3 * x], row[3 * x + 1], row[3 * x + 2]};
    previous = row;
  }
  return image;
}

std::vector<unsigned char> slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

bool isWhite(const Rgb& p) { return p == Rgb{255, 255, 255}; }

}  // namespace

TEST_CASE("writePng writes a PNG that decodes to the same pixels", "[plot]") {
  Image image(7, 5, {10, 20, 30});
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      image.at(x, y) = {static_cast<std::uint8_t>(37 * x + 11 * y),
                        static_cast<std::uint8_t>(255 - 29 * y), static_cast<std::uint8_t>(x * y)};
    }
  }
  image.at(6, 4) = {255, 0, 128};
  const auto dir = std::filesystem::temp_directory_path() / "avatar-test-plot-png";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "small.png").string();
  writePng(path, image);
  const Image decoded = decodePng(slurp(path));
  REQUIRE(decoded.width() == 7);
  REQUIRE(decoded.height() == 5);
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) CHECK(decoded.at(x, y) == image.at(x, y));
  }
  std::filesystem::remove_all(dir);
}

TEST_CASE("writePng to an unwritable place throws naming the path and leaves no file", "[plot]") {
  const std::string path = "/nonexistent-dir/x.png";
  try {
    writePng(path, Image(4, 4));
    FAIL("writePng did not throw");
  } catch (const std::runtime_error& e) {
    CHECK(std::string(e.what()).find(path) != std::string::npos);
  }
  CHECK_FALSE(std::filesystem::exists(path));
}

TEST_CASE("drawText puts ink inside its box and nowhere else", "[plot]") {
  for (const bool vertical : {false, true}) {
    Image image(120, 80);
    const int scale = 3;
    const int x = 20;
    const int y = vertical ? 60 : 15;
    const std::string text = "Ag";
    drawText(image, x, y, text, {0, 0, 0}, scale, TextAlign::Left, vertical);
    const int along = textWidthPx(text, scale);
    const int across = textHeightPx(scale);
    // Box in image pixels: horizontal text grows right and down, vertical text grows up and right.
    const int x0 = x;
    const int x1 = vertical ? x + across - 1 : x + along - 1;
    const int y0 = vertical ? y - along + 1 : y;
    const int y1 = vertical ? y : y + across - 1;
    int inside = 0;
    int outside = 0;
    int descender = 0;
    for (int py = 0; py < image.height(); ++py) {
      for (int px = 0; px < image.width(); ++px) {
        if (isWhite(image.at(px, py))) continue;
        const bool in = px >= x0 && px <= x1 && py >= y0 && py <= y1;
        (in ? inside : outside) += 1;
        // The g's tail lies beyond the cap height (7 rows), towards the box's far side.
        if (vertical ? px >= x + 7 * scale : py >= y + 7 * scale) ++descender;
      }
    }
    CHECK(inside > 0);
    CHECK(outside == 0);
    CHECK(descender > 0);
  }
}

TEST_CASE("every printable ASCII glyph has ink except the space", "[plot]") {
  for (int c = 33; c <= 126; ++c) {
    Image image(10, 12);
    drawText(image, 2, 1, std::string(1, static_cast<char>(c)), {0, 0, 0}, 1);
    bool ink = false;
    for (int y = 0; y < image.height(); ++y) {
      for (int x = 0; x < image.width(); ++x) ink = ink || !isWhite(image.at(x, y));
    }
    INFO("character " << static_cast<char>(c));
    CHECK(ink);
  }
  CHECK(textWidthPx("", 2) == 0);
  CHECK(textWidthPx("ab", 2) == 22);
}

TEST_CASE("fillCircle covers pi r^2 pixels", "[plot]") {
  for (const double r : {5.0, 12.5, 30.0}) {
    Image image(100, 100);
    fillCircle(image, 50.3, 49.6, r, {0, 0, 0});
    int covered = 0;
    for (int y = 0; y < image.height(); ++y) {
      for (int x = 0; x < image.width(); ++x) covered += image.at(x, y).r < 128 ? 1 : 0;
    }
    CHECK(covered == Approx(M_PI * r * r).epsilon(0.05));
  }
  // Shapes outside the canvas are clipped, not errors.
  Image image(10, 10);
  fillCircle(image, -50, -50, 20, {0, 0, 0});
  drawLine(image, -100, 5, 200, 5, {0, 0, 0}, 3);
  fillPolygon(image, {{-5, -5}, {30, -5}, {30, 30}}, {0, 0, 0});
  CHECK(image.at(5, 5) == Rgb{0, 0, 0});
}

TEST_CASE("fillPolygon fills by the even-odd rule", "[plot]") {
  Image image(60, 60);
  // A square with a square hole, as one self-overlapping outline.
  fillPolygon(image,
              {{5, 5},
               {55, 5},
               {55, 55},
               {5, 55},
               {5, 5},
               {20, 20},
               {40, 20},
               {40, 40},
               {20, 40},
               {20, 20}},
              {0, 0, 0});
  CHECK(image.at(10, 30) == Rgb{0, 0, 0});
  CHECK(isWhite(image.at(30, 30)));
  CHECK(isWhite(image.at(58, 58)));
}

TEST_CASE("renderLineChart draws the data where the frame maps them", "[plot]") {
  LineChart chart;
  chart.title = "y = x";
  chart.xLabel = "x";
  chart.yLabel = "y";
  Series s;
  for (int i = 0; i <= 20; ++i) {
    s.x.push_back(i / 20.0);
    s.y.push_back(i / 20.0);
  }
  chart.series.push_back(s);
  const Image image = renderLineChart(chart, 640, 480);
  REQUIRE(image.width() == 640);
  REQUIRE(image.height() == 480);
  const ChartFrame f = lineChartFrame(chart, 640, 480);
  CHECK(f.xMin < 0.0);  // 5% padding
  CHECK(f.xMax > 1.0);
  const int px = static_cast<int>(std::lround(f.toPixelX(0.5)));
  const int py = static_cast<int>(std::lround(f.toPixelY(0.5)));
  bool ink = false;
  for (int dy = -2; dy <= 2; ++dy) {
    for (int dx = -2; dx <= 2; ++dx) ink = ink || !isWhite(image.at(px + dx, py + dy));
  }
  CHECK(ink);
  // Far from the line, between grid lines, the plot is blank.
  CHECK(isWhite(image.at(static_cast<int>(f.toPixelX(0.9)), static_cast<int>(f.toPixelY(0.1)))));
}

TEST_CASE("nice ticks step by 1, 2 or 5 x 10^k and print compactly", "[plot]") {
  const Ticks unit = niceTicks(-0.05, 1.05);
  CHECK(unit.labels == std::vector<std::string>{"0.0", "0.2", "0.4", "0.6", "0.8", "1.0"});
  const Ticks small = niceTicks(0.0, 0.3);
  CHECK(small.labels.at(1) == "0.05");
  const Ticks large = niceTicks(0.0, 3e5);
  CHECK(std::find(large.labels.begin(), large.labels.end(), "1.5e+05") != large.labels.end());
  for (const auto& [lo, hi] : std::vector<std::pair<double, double>>{{0, 1},
                                                                     {-3.7, 12.1},
                                                                     {1e-7, 3e-7},
                                                                     {-1e6, 1e6},
                                                                     {5, 5},
                                                                     {17, 123},
                                                                     {1e300, 1.1e300},
                                                                     {-1e308, 1e308},
                                                                     {NAN, 1}}) {
    const Ticks t = niceTicks(lo, hi);
    INFO(lo << " .. " << hi);
    CHECK(t.values.size() >= 4);
    CHECK(t.values.size() <= 9);
    CHECK(t.values.size() == t.labels.size());
  }
}

TEST_CASE("colour maps have the published end colours", "[plot]") {
  const auto near = [](Rgb a, Rgb b) {
    return std::abs(a.r - b.r) <= 2 && std::abs(a.g - b.g) <= 2 && std::abs(a.b - b.b) <= 2;
  };
  CHECK(near(viridis(0.0), {68, 1, 84}));
  CHECK(near(viridis(1.0), {253, 231, 37}));
  CHECK(near(viridis(-3.0), {68, 1, 84}));
  CHECK(near(viridis(7.0), {253, 231, 37}));
  const Rgb white = diverging(0.5);
  CHECK(white.r > 240);
  CHECK(white.g > 240);
  CHECK(white.b > 240);
  CHECK(diverging(0.0).b > diverging(0.0).r);
  CHECK(diverging(1.0).r > diverging(1.0).b);
}

TEST_CASE("maps and roses render at the requested size", "[plot]") {
  ScatterMap scatter;
  scatter.x = {0, 1, 2, NAN};
  scatter.y = {0, 1, 0, 1};
  scatter.value = {1, 2, 3, 4};
  const Image s = renderScatterMap(scatter, 500, 400);
  CHECK(s.width() == 500);
  CHECK(s.height() == 400);

  DiskMap disk;
  disk.valueAt = [](double u, double v) { return u > 0.5 ? NAN : u + v; };
  const Image d = renderDiskMap(disk, 300);
  CHECK(d.width() == 300);
  CHECK(d.height() == 300);

  PolarRose rose;
  rose.sectorValues = {4, 1, 1, 1};
  const Image r = renderPolarRose(rose, 400);
  REQUIRE(r.width() == 400);
  // The long first sector (0 to 90 degrees) reaches 60 px out at 20 degrees (the disk's radius
  // is about 150 px); the short second one does not reach as far at 135 degrees.
  const int cx = 200;
  const int cy = 212;
  CHECK(r.at(cx + 56, cy - 21) == Rgb{31, 119, 180});
  CHECK(r.at(cx - 42, cy - 42) != Rgb{31, 119, 180});
}
