// Filters on whole volumes: Gaussian smoothing (the point-spread function of synthetic scans and
// the denoising step of the pipeline) and the gradient magnitude (the edge map).
#pragma once

#include "avatar/imaging/volume.h"

namespace avatar {

/// Separable Gaussian of standard deviation sigma_vox (truncated at 3 sigma, edges clamped),
/// in place; TBB-parallel over image lines. sigma_vox <= 0 leaves the volume unchanged.
/// OpenVDB's tools::Filter works on sparse grids; for a dense scan a separable pass over
/// contiguous lines is simpler and faster, hence our own.
void gaussianSmooth(Volume& volume, double sigma_vox);

/// |grad I| by central differences (one-sided at the faces), intensity per voxel.
Volume gradientMagnitude(const Volume& volume);

}  // namespace avatar
