#include "avatar/dem/plot/colormap.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace avatar::plot {

namespace {

template <std::size_t N>
Rgb interpolate(const std::array<Rgb, N>& stops, double t) {
  if (!(t > 0.0)) return stops.front();  // NaN too
  if (t >= 1.0) return stops.back();
  const double s = t * (N - 1);
  const std::size_t i = std::min(static_cast<std::size_t>(s), N - 2);
  const double f = s - static_cast<double>(i);
  const auto lerp = [f](std::uint8_t a, std::uint8_t b) {
    return static_cast<std::uint8_t>(std::lround(a + (b - a) * f));
  };
  const Rgb& a = stops[i];
  const Rgb& b = stops[i + 1];
  return {lerp(a.r, b.r), lerp(a.g, b.g), lerp(a.b, b.b)};
}

// Evenly spaced samples of the published maps; linear interpolation between them stays within
// a few levels of the full 256-entry tables.
constexpr std::array<Rgb, 9> kViridis = {{{68, 1, 84},
                                          {71, 44, 122},
                                          {59, 81, 139},
                                          {44, 113, 142},
                                          {33, 144, 141},
                                          {39, 173, 129},
                                          {92, 200, 99},
                                          {170, 220, 50},
                                          {253, 231, 37}}};

constexpr std::array<Rgb, 9> kBlueWhiteRed = {{{33, 102, 172},
                                               {67, 147, 195},
                                               {146, 197, 222},
                                               {209, 229, 240},
                                               {247, 247, 247},
                                               {253, 219, 199},
                                               {244, 165, 130},
                                               {214, 96, 77},
                                               {178, 24, 43}}};

}  // namespace

Rgb viridis(double t) { return interpolate(kViridis, t); }

Rgb diverging(double t) { return interpolate(kBlueWhiteRed, t); }

double normalise(double value, double lo, double hi) {
  return hi > lo ? (value - lo) / (hi - lo) : 0.5;
}

}  // namespace avatar::plot
