// Irregular "sand-like" grains whose shape statistics match a Sand Atlas table.
//
// A grain is star-shaped: r(u) = r_ellipsoid(u) * exp(roughness * f(u)), where the ellipsoid's
// ratios S/I and I/L are drawn from the table's rows and f is a random smooth field on the
// sphere of unit RMS (a sum of plane waves cos(pi k u.d + phase), degrees k = 2..10 with amplitude
// k^-spectralSlope). calibrateSandGrains() picks roughness and spectralSlope so that the median
// convexity and sphericity match, then rescales the drawn ratios so the median S/I and I/L match.
#pragma once

#include "avatar/vdb/avatar_builders.h"
#include "avatar/vdb/shape/sand_atlas.h"
#include "avatar/vdb/shape/shape_statistics.h"

#include <cstdint>
#include <functional>
#include <utility>
#include <vector>

namespace avatar {

struct SandGrainModel {
  double roughness = 0.1;      ///< RMS of the log-radius perturbation
  double spectralSlope = 2.0;  ///< amplitude of degree k is proportional to k^-slope
  double flatnessScale = 1.0;  ///< drawn S/I is multiplied by this (calibrated)
  double elongationScale = 1.0;
  std::vector<std::pair<double, double>> ratios;  ///< (S/I, I/L) of the table's grains
};

/// r(u) in voxels for the grain numbered `seed`, volume-equivalent diameter about diameter_vox.
std::function<double(const Eigen::Vector3d&)> sandGrainRadius(const SandGrainModel& model,
                                                               double diameter_vox, uint64_t seed);

/// Calibrates a model on `batch` grains 20 voxels across, measured on OpenVDB meshes of their
/// zero level sets like the atlas's and like shapeStatistics(avatar) (seconds, not minutes).
SandGrainModel calibrateSandGrains(const std::vector<SandAtlasGrain>& table, int batch = 32,
                                   uint64_t seed = 1);

/// One avatar of the model (grain number `seed`).
AvatarPtr makeSandGrain(const SandGrainModel& model, double diameter_vox, uint64_t seed,
                        const AvatarOptions& options = {});

/// Medians of the four statistics over grains `seed .. seed + batch - 1` (quick level-set meshes).
ShapeMedians modelMedians(const SandGrainModel& model, int batch, uint64_t seed);

}  // namespace avatar
