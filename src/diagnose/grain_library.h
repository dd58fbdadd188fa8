// The avatars a diagnosis simulates, from the grain information a user has: generic spheres or
// irregular grains of the test's D50, grains generated to a Sand Atlas table's shape statistics
// (sand_grains.h), or the sand's own avatars (a folder of .vdb files, e.g. from avatar image).
#pragma once

#include "avatar/vdb/avatar.h"

#include <cstddef>
#include <string>
#include <vector>

namespace avatar {

/// What the library is made of: `shape` sphere | irregular | sand | given, `source` the Sand
/// Atlas table (sand) or the avatar folder (given; a specimen folder's avatars/ is taken where
/// the folder itself holds none).
struct GrainSource {
  std::string shape = "sphere";
  std::string source;
};

/// sand or given: grains from the sand's own information (a Sand Atlas table or its avatars), not
/// generic ones.
inline bool isTheSandsGrains(const std::string& shape) {
  return shape == "sand" || shape == "given";
}

/// Distinct avatars generated when none are asked for: a sample of a Sand Atlas table's shapes
/// (16), four of a generic shape (DemSimulatorOptions::shapes); given avatars are all used.
inline std::size_t defaultDistinctGrains(const std::string& shape) {
  return shape == "sand" ? 16 : 4;
}

/// The shapes a library can be made of, for messages.
constexpr const char* kGrainShapes = "sphere, irregular, sand (--sand-atlas) or given (--avatars)";

/// `count` generated grains (sphere, irregular, sand), graded D50 (1 +- 0.18) as equal grains
/// crystallise in a small periodic cell, at `voxelsPerDiameter` voxels across D50; or every
/// avatar of the given folder in the order of their ids (their own size, voxel size and
/// density). Throws std::invalid_argument for an unknown shape or a missing source, and
/// std::runtime_error naming the file for a source it cannot read.
std::vector<AvatarPtr> diagnosisGrains(const GrainSource& grains, std::size_t count, double d50_m,
                                       double voxelsPerDiameter, double density_kg_m3);

/// The given avatar folder (the folder, or its avatars/ where only that holds avatars).
std::string givenAvatarFolder(const std::string& dir);

/// A fingerprint of the source's content (FNV-1a of the table's bytes, or of the avatar files'
/// names and bytes), empty for generated shapes: a checkpoint is valid for these grains only,
/// wherever the files lie.
std::string grainSourceFingerprint(const GrainSource& grains);

/// For sand and given grains, one line (ending in a newline) for the report: what the grains
/// became at the simulated resolution, their median flatness, elongation, sphericity and
/// convexity (beside the table's for sand). A level set 8 voxels across keeps the form and
/// smooths the roughness away. Empty for generated shapes.
std::string grainLibraryNote(const GrainSource& grains, const std::vector<AvatarPtr>& library,
                             double d50_m, double voxelsPerDiameter);

}  // namespace avatar
