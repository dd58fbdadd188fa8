// Colour maps from a normalised value to a colour: viridis for magnitudes (perceptually uniform,
// readable in grey scale and by colour-blind readers) and blue-white-red for signed quantities.
#pragma once

#include "avatar/dem/plot/raster.h"

namespace avatar::plot {

/// Matplotlib's viridis, interpolated between 9 of its colours; t is clamped to [0, 1] and NaN
/// maps to 0.
Rgb viridis(double t);
/// ColorBrewer's RdBu reversed: blue at 0, near-white at 0.5, red at 1; t clamped as above.
Rgb diverging(double t);

/// Where `value` lies in [lo, hi], as a fraction (unclamped; 0.5 when the range is empty).
double normalise(double value, double lo, double hi);

}  // namespace avatar::plot
