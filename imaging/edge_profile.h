// The intensity across a blurred grain edge: I(d) = v + (g - v) Phi(-d / sigma) for a signed
// distance d (negative inside), grain mean g, void mean v and Gaussian blur sigma. Inverting it
// turns intensities into distances within the edge band, exactly for a plane.
#pragma once

#include "avatar/imaging/grain_level_set.h"

namespace avatar {

/// The standard normal quantile Phi^-1(u), 0 < u < 1 (Acklam's approximation and a Halley
/// step: ~1e-15).
double inverseNormalCdf(double u);

/// Signed distance (voxels) from the edge for an intensity, with u = (I - v) / (g - v) clamped
/// to [0.01, 0.99] (|d| <= 2.33 sigma); dDistance_dIntensity receives the slope.
double edgeDistance_vox(double intensity, const PhaseModel& phases,
                        double* dDistance_dIntensity = nullptr);

}  // namespace avatar
