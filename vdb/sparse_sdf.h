// The compact narrow-band signed-distance field that an avatar keeps in memory.
//
// Why not an openvdb::FloatGrid in memory? Measured on this machine (openvdb-facts.md), a default
// FloatGrid costs 422 KB for a D = 23 voxel grain and even Tree3<float,4,3> 158 KB, more than a
// dense box: at grain sizes the fixed cost of internal nodes and 8^3 leaves dominates, and
// OpenVDB has no 8-bit value type with exact decoding. This field keeps VDB's layout ideas (a
// shallow tree of blocks, tiles for uniform regions, a value mask inside each block) with sizes
// chosen for grains:
//   - a table of 4^3-voxel blocks over the grain's box: a block is an outside tile, an inside tile,
//     or an index to a block header;
//   - a header (10 bytes) holds an integer plane (the SDF is nearly linear over 4 voxels), a mask
//     of which of its eight 2^3 sub-bricks are stored, and the sign of the others;
//   - a stored sub-brick holds eight 8-bit residuals from the plane, in 1/256 voxel, or in 2^k/256
//     in blocks too curved for that (two codes mark a value that still did not fit, with its sign).
// Every value is an exact multiple of 1/256 voxel, decoded with integer arithmetic. Sub-bricks are
// stored where any voxel has -bandInterior <= phi <= bandExterior. OpenVDB stays the exchange
// format: toFloatGrid() / fromFloatGrid() in avatar_io.h.
#pragma once

#include "avatar/vdb/dense_sdf.h"
#include "avatar/vdb/stencil_sampler.h"

#include <Eigen/Core>

#include <algorithm>
#include <cstdint>
#include <vector>

namespace avatar {

/// Width of the stored band, in voxels.
struct BandWidth {
  float interior_vox = 2.8f;  ///< stored depth inside the surface
  float exterior_vox = 1.8f;  ///< stored height outside the surface
};

class SparseSdf {
 public:
  static constexpr int kBlockLog2 = 2;                 ///< blocks of 4^3 voxels
  static constexpr int kBlock = 1 << kBlockLog2;
  static constexpr float kStep_vox = 1.f / 256.f;       ///< value resolution
  /// Residuals that did not fit in 8 bits keep only their sign: these two codes.
  static constexpr int8_t kInvalidInside = -128;
  static constexpr int8_t kInvalidOutside = 127;
  static constexpr int kMaxResidual = 126;

  SparseSdf() = default;

  /// Compresses a dense SDF (voxel units). Voxels far from the surface only need the right sign.
  static SparseSdf fromDense(const DenseSdf& dense, const BandWidth& band = BandWidth());

  /// Decodes into a dense box covering the block table; values that are not stored (beyond the
  /// band, or that did not fit) become -clampValue_vox() inside and +clampValue_vox() outside.
  DenseSdf toDense() const;

  /// Value at an integer voxel index. Returns false where nothing real is stored: tiles, unstored
  /// sub-bricks (the block's plane is extrapolated, kept beyond the band edge), residuals that did
  /// not fit and voxels outside the table (+-clampValue_vox()).
  bool value(int i, int j, int k, float& phi_vox) const;

  /// phi and d(phi)/d(index) at a point in index coordinates (voxel units), from the 20 values
  /// of one 3x3x3 fetch (stencil_sampler.h). The fetch resolves the 2x2x2 sub-bricks that the
  /// stencil always spans once each, then decodes values without further lookups.
  PhiGrad sample(float x, float y, float z) const;

  /// The same sample through value() for every voxel: the reference the fast path is tested on.
  PhiGrad sampleByValue(float x, float y, float z) const {
    return sampleStencil([this](int i, int j, int k, float& v) { return value(i, j, k, v); }, x, y, z);
  }

  const Eigen::Vector3i& loIndex() const { return lo_; }
  Eigen::Vector3i voxelDims() const { return blockDims_ * kBlock; }
  const BandWidth& band() const { return band_; }
  float clampValue_vox() const { return clamp_vox_; }
  std::size_t storedSubBricks() const { return residuals_.size() / 8; }
  std::size_t storedBlocks() const { return headers_.size(); }

  /// Bytes held by this field (its own object plus its heap arrays).
  std::size_t memoryBytes() const;

  bool operator==(const SparseSdf& o) const;

  /// Exact binary form (little-endian), stored beside the float grid in avatar .vdb files.
  std::vector<uint8_t> toBytes() const;
  /// Inverse of toBytes(); throws std::runtime_error naming what is inconsistent.
  static SparseSdf fromBytes(const std::vector<uint8_t>& bytes);

 private:
  struct BlockHeader {
    int16_t base;          ///< plane value at the block centre, in 1/128 voxel
    int8_t slope[3];       ///< plane slope per voxel, in 1/128
    uint8_t storedMask;    ///< bit s: sub-brick s is stored
    uint8_t insideMask;    ///< bit s: sub-brick s (if not stored) lies inside the grain
    uint8_t residualShift;  ///< residuals are in units of 2^shift / 256 voxel (curved blocks)
    uint16_t firstSubBrick;
  };
  static BlockHeader fitPlane(const float v[4][4][4], const BandWidth& band);
  static constexpr uint16_t kOutsideTile = 0xFFFF;
  static constexpr uint16_t kInsideTile = 0xFFFE;

  Eigen::Vector3i lo_ = Eigen::Vector3i::Zero();         ///< index of the table's first voxel
  Eigen::Vector3i blockDims_ = Eigen::Vector3i::Zero();  ///< blocks along x, y, z
  BandWidth band_;
  float clamp_vox_ = 5.f;
  std::vector<uint16_t> blockTable_;
  std::vector<BlockHeader> headers_;
  std::vector<int8_t> residuals_;  ///< 8 per stored sub-brick
};

inline PhiGrad SparseSdf::sample(float x, float y, float z) const {
  const StencilAxis ax[3] = {stencilAxis(x), stencilAxis(y), stencilAxis(z)};
  // Stencil voxel o (0..2) on axis a lies in sub-brick first[a] + pick[a][o], at offset bit[a][o].
  int first[3], pick[3][3], bit[3][3];
  const int lo[3] = {lo_.x(), lo_.y(), lo_.z()};
  for (int a = 0; a < 3; ++a) {
    const int l = ax[a].base - lo[a];
    first[a] = l >> 1;  // arithmetic shift: floor division, also for negative l
    for (int o = 0; o < 3; ++o) {
      pick[a][o] = ((l + o) >> 1) - first[a];
      bit[a][o] = (l + o) & 1;
    }
  }
  // Resolve the 8 sub-bricks: residual pointer and plane value at the sub-brick's first voxel.
  const int8_t* res[2][2][2];
  int q0[2][2][2], step[2][2][2][3], unit[2][2][2];
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      for (int k = 0; k < 2; ++k) {
        res[i][j][k] = nullptr;
        const int sb[3] = {first[0] + i, first[1] + j, first[2] + k};
        const int b[3] = {sb[0] >> 1, sb[1] >> 1, sb[2] >> 1};
        if (sb[0] < 0 || sb[1] < 0 || sb[2] < 0 || b[0] >= blockDims_.x() || b[1] >= blockDims_.y() ||
            b[2] >= blockDims_.z())
          continue;
        const uint16_t entry = blockTable_[static_cast<std::size_t>(b[0]) +
                                           static_cast<std::size_t>(blockDims_.x()) *
                                               (static_cast<std::size_t>(b[1]) +
                                                static_cast<std::size_t>(blockDims_.y()) * b[2])];
        if (entry >= kInsideTile) continue;
        const BlockHeader& h = headers_[entry];
        const int s = (sb[0] & 1) | ((sb[1] & 1) << 1) | ((sb[2] & 1) << 2);
        if (!(h.storedMask >> s & 1)) continue;
        res[i][j][k] = residuals_.data() +
                       8 * (std::size_t(h.firstSubBrick) + std::size_t(__builtin_popcount(h.storedMask & ((1u << s) - 1u))));
        q0[i][j][k] = 2 * h.base;
        unit[i][j][k] = 1 << h.residualShift;
        for (int a = 0; a < 3; ++a) {
          q0[i][j][k] += h.slope[a] * (4 * (sb[a] & 1) - 3);
          step[i][j][k][a] = 2 * h.slope[a];
        }
      }
  bool stored = true;
  auto fetch = [&](int oi, int oj, int ok, float& v) {
    const int i = pick[0][oi], j = pick[1][oj], k = pick[2][ok];
    const int8_t* r = res[i][j][k];
    const int dx = bit[0][oi], dy = bit[1][oj], dz = bit[2][ok];
    const int8_t code = r ? r[dx | (dy << 1) | (dz << 2)] : kInvalidInside;
    if (r && code != kInvalidInside && code != kInvalidOutside) {
      const int* st = step[i][j][k];
      v = float(q0[i][j][k] + st[0] * dx + st[1] * dy + st[2] * dz + code * unit[i][j][k]) * kStep_vox;
      return;
    }
    stored = false;  // rare: beyond the band or a value that did not fit; take the slow path
    value(ax[0].base + oi, ax[1].base + oj, ax[2].base + ok, v);
  };
  const int cx = ax[0].cell, cy = ax[1].cell, cz = ax[2].cell;
  float v[3][3][3];
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      for (int k = 0; k < 2; ++k) fetch(cx + i, cy + j, cz + k, v[cx + i][cy + j][cz + k]);
  const int ex = 2 - 2 * cx, ey = 2 - 2 * cy, ez = 2 - 2 * cz;
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) {
      fetch(ex, cy + a, cz + b, v[ex][cy + a][cz + b]);
      fetch(cx + a, ey, cz + b, v[cx + a][ey][cz + b]);
      fetch(cx + a, cy + b, ez, v[cx + a][cy + b][ez]);
    }
  PhiGrad out;
  phiGradFromStencil(v, ax, out);
  out.outsideBand = !stored;
  return out;
}

// Inline: the slow path of sample() and every exact voxel query.
inline bool SparseSdf::value(int i, int j, int k, float& phi_vox) const {
  const int li = i - lo_.x(), lj = j - lo_.y(), lk = k - lo_.z();
  const int bx = li >> kBlockLog2, by = lj >> kBlockLog2, bz = lk >> kBlockLog2;
  if (li < 0 || lj < 0 || lk < 0 || bx >= blockDims_.x() || by >= blockDims_.y() ||
      bz >= blockDims_.z()) {
    phi_vox = clamp_vox_;
    return false;
  }
  const uint16_t entry = blockTable_[static_cast<std::size_t>(bx) +
                                     static_cast<std::size_t>(blockDims_.x()) *
                                         (static_cast<std::size_t>(by) +
                                          static_cast<std::size_t>(blockDims_.y()) * bz)];
  if (entry >= kInsideTile) {
    phi_vox = entry == kInsideTile ? -clamp_vox_ : clamp_vox_;
    return false;
  }
  const BlockHeader& h = headers_[entry];
  const int lx = li & (kBlock - 1), ly = lj & (kBlock - 1), lz = lk & (kBlock - 1);
  const int s = ((lx >> 1) | ((ly >> 1) << 1) | ((lz >> 1) << 2));
  const int planeQ = 2 * h.base + h.slope[0] * (2 * lx - 3) + h.slope[1] * (2 * ly - 3) +
                     h.slope[2] * (2 * lz - 3);
  if (!(h.storedMask >> s & 1)) {
    // Every voxel of an unstored sub-brick lies beyond the band: extrapolate the block's plane,
    // kept on the right side of the band edge.
    const float plane = float(planeQ) * kStep_vox;
    phi_vox = (h.insideMask >> s & 1) ? std::clamp(plane, -clamp_vox_, -band_.interior_vox)
                                      : std::clamp(plane, band_.exterior_vox, clamp_vox_);
    return false;
  }
  const unsigned below = h.storedMask & ((1u << s) - 1u);
  const std::size_t brick = h.firstSubBrick + static_cast<std::size_t>(__builtin_popcount(below));
  const int8_t r = residuals_[brick * 8 + static_cast<std::size_t>(((lx & 1) | ((ly & 1) << 1) | ((lz & 1) << 2)))];
  if (r == kInvalidInside || r == kInvalidOutside) {
    phi_vox = r == kInvalidInside ? -clamp_vox_ : clamp_vox_;
    return false;
  }
  phi_vox = float(planeQ + r * (1 << h.residualShift)) * kStep_vox;
  return true;
}

}  // namespace avatar
