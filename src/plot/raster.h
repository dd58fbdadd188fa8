// An RGB image in memory and the few drawing primitives the charts need (lines, rectangles,
// circles, polygons, bitmap text). Everything clips to the image silently, so a chart never has
// to check whether a marker or label pokes out of the canvas.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace avatar::plot {

struct Rgb {
  std::uint8_t r, g, b;
};

inline bool operator==(const Rgb& a, const Rgb& b) {
  return a.r == b.r && a.g == b.g && a.b == b.b;
}
inline bool operator!=(const Rgb& a, const Rgb& b) { return !(a == b); }

/// Row-major 8-bit RGB pixels; (0, 0) is the top-left pixel, y grows downwards (as in PNG).
class Image {
 public:
  /// Throws std::invalid_argument unless width and height are positive.
  Image(int width, int height, Rgb background = {255, 255, 255});

  int width() const { return width_; }
  int height() const { return height_; }
  bool contains(int x, int y) const { return x >= 0 && y >= 0 && x < width_ && y < height_; }
  /// Throws std::out_of_range outside the image (the primitives below clip instead).
  Rgb& at(int x, int y);
  const Rgb& at(int x, int y) const;
  /// Mixes `color` into pixel (x, y) with weight `alpha` in [0, 1]; ignored outside the image.
  /// Anti-aliased edges go through here.
  void blend(int x, int y, Rgb color, double alpha);

 private:
  std::size_t index(int x, int y) const;  ///< throws std::out_of_range outside the image

  int width_;
  int height_;
  std::vector<Rgb> pixels_;
};

/// A segment with round caps, `widthPx` wide, anti-aliased; consecutive segments of a polyline
/// therefore join without gaps.
void drawLine(Image& image, double x0, double y0, double x1, double y1, Rgb color,
              double widthPx = 1.0);
/// Pixels x0..x1 by y0..y1, both corners included, in either order.
void fillRect(Image& image, int x0, int y0, int x1, int y1, Rgb color);
/// Outline of the rectangle x0..x1 by y0..y1 (corners included), one pixel wide.
void drawRect(Image& image, int x0, int y0, int x1, int y1, Rgb color);
/// Disk centred at (cx, cy) in pixel coordinates (pixel centres at integers), anti-aliased
/// so that exactly the pixels whose centres lie inside get more than half of `color`.
void fillCircle(Image& image, double cx, double cy, double radiusPx, Rgb color);
/// Circle outline of the given stroke width.
void drawCircle(Image& image, double cx, double cy, double radiusPx, Rgb color,
                double widthPx = 1.0);
/// Even-odd fill (self-intersections and holes behave as in SVG's evenodd), anti-aliased by
/// 4 sub-scanlines per pixel row.
void fillPolygon(Image& image, const std::vector<std::pair<double, double>>& vertices, Rgb color);

enum class TextAlign { Left, Center, Right };

/// 5x7 bitmap font: every printable ASCII character (32..126); anything else prints as '?'.
/// Each glyph cell is 5 x 9 font pixels (7 rows above the baseline plus 2 for descenders of
/// g j p q y , ;) and glyphs are 1 font pixel apart; one font pixel is `scale` image pixels.
/// (x, y) is the top of the text box; `align` says whether x is its left edge, centre or right
/// edge. With `vertical`, the text is rotated 90 degrees counter-clockwise (reads bottom to top,
/// as y-axis labels do): x is then the left edge of the rotated box, and y its bottom (Left),
/// centre (Center) or top (Right).
void drawText(Image& image, int x, int y, const std::string& text, Rgb color, int scale = 2,
              TextAlign align = TextAlign::Left, bool vertical = false);
/// drawText with a 1-font-pixel halo of `halo` around the glyphs, for labels over colour fields.
void drawTextWithHalo(Image& image, int x, int y, const std::string& text, Rgb color, Rgb halo,
                      int scale = 2, TextAlign align = TextAlign::Left);
/// Length of the text box along the reading direction, in image pixels.
int textWidthPx(const std::string& text, int scale);
/// Height of the text box across the reading direction (cap height plus descenders).
int textHeightPx(int scale);

}  // namespace avatar::plot
