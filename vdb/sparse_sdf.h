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
#include <array>
#include <cstdint>
#include <type_traits>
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

  /// A cached accessor, like OpenVDB's ValueAccessor but caching resolved sub-bricks,
  /// direct-mapped on the low kSlotsLog2PerAxis bits of the sub-brick index per axis, so that
  /// consecutive samples of nearby points look each sub-brick up once. The 2x2x2 sub-bricks of
  /// one stencil never collide with each other (any size >= 1). kDecoded: a slot holds its 8
  /// decoded values (a load costs more, a sample less: right when most samples hit the cache);
  /// otherwise the plane at its 8 voxels and where its residuals are (decoded per sample).
  /// One per thread and field; it points to the field.
  template <int kSlotsLog2PerAxis, bool kDecoded>
  class BasicAccessor {
   public:
    explicit BasicAccessor(const SparseSdf& field) : field_(&field) {
      std::fill(std::begin(keys_), std::end(keys_), -1);
    }
    /// phi and d(phi)/d(index) at a point in index coordinates (voxel units), from the 20 values
    /// of one 3x3x3 stencil (stencil_sampler.h), which always spans 2x2x2 sub-bricks.
    PhiGrad sample(float x, float y, float z);
    /// The value at the voxel nearest to (x, y, z), index coordinates, through the cache: a
    /// one-lookup bound for screening, since phi there differs from phi at the point by at most
    /// sqrt(3)/2 voxel. Beyond the band it is a bounded estimate (at least the band edge).
    float nearestValue(float x, float y, float z);

   private:
    static constexpr int kMask = (1 << kSlotsLog2PerAxis) - 1;
    static constexpr int kSlots = 1 << (3 * kSlotsLog2PerAxis);
    /// Plane slot: a value costs a byte load and one multiply-add. Unstored sub-bricks keep
    /// bounded estimates.
    struct PlaneSlot {
      const int8_t* residuals;  ///< nullptr: not stored, use estimate[]
      float unit_vox;           ///< residual unit, voxels
      union {
        float plane_vox[8];     ///< the block's plane at the 8 voxels (stored)
        float estimate[8];      ///< bounded estimates (not stored)
      };
    };
    /// Decoded slot: the 8 values (bounded estimates where not real) and which are real.
    struct DecodedSlot {
      float value_vox[8];
      unsigned realMask;  ///< bit n: value n is a real stored depth
    };
    using Slot = std::conditional_t<kDecoded, DecodedSlot, PlaneSlot>;
    /// The slot of sub-brick (sx, sy, sz), resolved on a miss.
    Slot& resolve(int sx, int sy, int sz) {
      const int index = (sx & kMask) | ((sy & kMask) << kSlotsLog2PerAxis) | ((sz & kMask) << (2 * kSlotsLog2PerAxis));
      const int key = (sx & 0x3FF) | ((sy & 0x3FF) << 10) | ((sz & 0x3FF) << 20);
      Slot& slot = slots_[index];
      if (keys_[index] != key) {
        keys_[index] = key;
        load(slot, sx, sy, sz);
      }
      return slot;
    }
    void load(Slot& slot, int sx, int sy, int sz) const;
    /// Value n (0..7) of a slot; clears `real` where it is not a real depth.
    float valueOf(const Slot& slot, int n, unsigned& real) const;
    const SparseSdf* field_;
    /// Keys apart from the slots: a new accessor clears 4 bytes a slot, not the whole slot.
    int keys_[kSlots];
    Slot slots_[kSlots];
  };
  /// For a few samples or a patch of nodes (a contact pair): 64 sub-bricks (an 8^3-voxel
  /// neighbourhood, 3 KB), cheap to make.
  using Accessor = BasicAccessor<2, false>;
  /// For repeated sweeps over one grain (an optimiser evaluating the same field many times): 4096
  /// decoded sub-bricks (a 32^3-voxel neighbourhood, 160 KB: allocate on the heap), which hold the
  /// whole band of a grain up to D = 30 voxels. Measured on the D = 23 sphere's nodes, warm (bench
  /// vdb): 0.95x a dense array, against 1.52x with Accessor; 1.27x with 4096 plane slots.
  using GrainAccessor = BasicAccessor<4, true>;

  /// One sample with a fresh accessor (prefer one Accessor for many samples).
  PhiGrad sample(float x, float y, float z) const {
    BasicAccessor<1, false> acc(*this);  // 8 slots: exactly one stencil's sub-bricks
    return acc.sample(x, y, z);
  }

  /// The same sample through value() for each of the 20 voxels: the reference the accessor is
  /// tested against.
  PhiGrad sampleByValue(float x, float y, float z) const {
    return sampleStencil([this](int i, int j, int k, float& v) { return value(i, j, k, v); }, x, y, z);
  }

  /// Whether any 4^3 block overlapping the voxel index box [lo, hi] stores values: false means
  /// every sample whose stencil lies in the box is beyond the band (a screen before sampling
  /// many points, where the clamped values beyond the band bound nothing).
  bool anyBlockStored(const Eigen::Vector3i& lo, const Eigen::Vector3i& hi) const;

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
  /// The block's integer plane at local voxel (lx, ly, lz) in 0..3, in 1/256 voxel.
  static int planeQ(const BlockHeader& h, int lx, int ly, int lz) {
    return 2 * h.base + h.slope[0] * (2 * lx - 3) + h.slope[1] * (2 * ly - 3) + h.slope[2] * (2 * lz - 3);
  }
  /// Block table entry of block (bx, by, bz), which must lie in the table.
  uint16_t blockEntry(unsigned bx, unsigned by, unsigned bz) const {
    return blockTable_[bx + std::size_t(blockDims_.x()) * (by + std::size_t(blockDims_.y()) * bz)];
  }
  /// The 8 residuals of stored sub-brick s (0..7) of a block.
  const int8_t* subBrickResiduals(const BlockHeader& h, unsigned s) const {
    return residuals_.data() + 8 * (std::size_t(h.firstSubBrick) + kBitCount[h.storedMask & ((1u << s) - 1u)]);
  }
  /// Bits set in a byte. A table, because the Debian baseline (x86-64 without POPCNT) turns
  /// __builtin_popcount into a library call, 12 % of a sample.
  static constexpr std::array<uint8_t, 256> kBitCount = [] {
    std::array<uint8_t, 256> t{};
    for (int b = 1; b < 256; ++b) t[std::size_t(b)] = uint8_t(t[std::size_t(b >> 1)] + (b & 1));
    return t;
  }();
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

// Not inlined: eight inlined copies in sample() cost 10 % of a sample (register and code pressure).
template <int L, bool D>
__attribute__((noinline)) void SparseSdf::BasicAccessor<L, D>::load(Slot& slot, int sx, int sy, int sz) const {
  const SparseSdf& f = *field_;
  // Unsigned compares: a negative sub-brick index wraps to a huge block index and fails too.
  const unsigned bx = unsigned(sx) >> 1, by = unsigned(sy) >> 1, bz = unsigned(sz) >> 1;
  if (bx < unsigned(f.blockDims_.x()) && by < unsigned(f.blockDims_.y()) && bz < unsigned(f.blockDims_.z())) {
    const uint16_t entry = f.blockEntry(bx, by, bz);
    const unsigned s = unsigned(sx & 1) | (unsigned(sy & 1) << 1) | (unsigned(sz & 1) << 2);
    if (entry < kInsideTile && (f.headers_[entry].storedMask >> s & 1)) {
      const BlockHeader& h = f.headers_[entry];
      const int8_t* residuals = f.subBrickResiduals(h, s);
      // Multiples of 1/256 voxel below 256 in magnitude: exact in float, as are the sums below.
      const int q0 = planeQ(h, 2 * (sx & 1), 2 * (sy & 1), 2 * (sz & 1));  // the sub-brick's first voxel
      const float unit_vox = float(1 << h.residualShift) * kStep_vox;
      // The sub-brick's plane at its corner n (bits: x, y, z).
      auto planeAt = [&](int n) {
        return float(q0 + 2 * (h.slope[0] * (n & 1) + h.slope[1] * (n >> 1 & 1) + h.slope[2] * (n >> 2 & 1))) *
               kStep_vox;
      };
      if constexpr (D) {
        unsigned real = 0;
        for (int n = 0; n < 8; ++n) {
          const int code = residuals[n];
          const float plane = planeAt(n);
          const bool fits = code != kInvalidInside && code != kInvalidOutside;
          slot.value_vox[n] = fits ? plane + float(code) * unit_vox : code == kInvalidInside ? -f.clamp_vox_ : f.clamp_vox_;
          real |= unsigned(fits) << n;
        }
        slot.realMask = real;
      } else {
        slot.residuals = residuals;
        for (int n = 0; n < 8; ++n) slot.plane_vox[n] = planeAt(n);
        slot.unit_vox = unit_vox;
      }
      return;
    }
  }
  // Tile, unstored sub-brick or outside the table: the slow path gives the bounded estimates.
  const int i0 = f.lo_.x() + 2 * sx, j0 = f.lo_.y() + 2 * sy, k0 = f.lo_.z() + 2 * sz;
  float* estimate;
  if constexpr (D) {
    slot.realMask = 0;
    estimate = slot.value_vox;
  } else {
    slot.residuals = nullptr;
    estimate = slot.estimate;
  }
  for (int n = 0; n < 8; ++n) f.value(i0 + (n & 1), j0 + (n >> 1 & 1), k0 + (n >> 2 & 1), estimate[n]);
}

template <int L, bool D>
__attribute__((always_inline)) inline float SparseSdf::BasicAccessor<L, D>::valueOf(const Slot& slot, int n,
                                                                                    unsigned& real) const {
  if constexpr (D) {
    real &= slot.realMask >> n;
    return slot.value_vox[n];
  } else {
    if (slot.residuals) {
      const int code = slot.residuals[n];
      if (code != kInvalidInside && code != kInvalidOutside) return slot.plane_vox[n] + float(code) * slot.unit_vox;
      real = 0;
      return code == kInvalidInside ? -field_->clamp_vox_ : field_->clamp_vox_;
    }
    real = 0;
    return slot.estimate[n];
  }
}

template <int L, bool D>
__attribute__((always_inline)) inline PhiGrad SparseSdf::BasicAccessor<L, D>::sample(float x, float y, float z) {
  const StencilAxis ax[3] = {stencilAxis(x), stencilAxis(y), stencilAxis(z)};
  // The 3 stencil voxels on each axis span exactly two sub-bricks, first[a] and first[a] + 1.
  int first[3], off[3];
  const int lo[3] = {field_->lo_.x(), field_->lo_.y(), field_->lo_.z()};
  for (int a = 0; a < 3; ++a) {
    const int l = ax[a].base - lo[a];
    first[a] = l >> 1;  // arithmetic shift: floor division, also for negative l
    off[a] = l & 1;
  }
  const Slot* sub[2][2][2];
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      for (int k = 0; k < 2; ++k) sub[i][j][k] = &resolve(first[0] + i, first[1] + j, first[2] + k);
  // Gather the 20 values once (the formulas read each several times).
  unsigned real = 1;
  float v[3][3][3];
  auto gather = [&](int i, int j, int k) {
    const int px = off[0] + i, py = off[1] + j, pz = off[2] + k;  // 0..3 in the 4^3 window
    v[i][j][k] = valueOf(*sub[px >> 1][py >> 1][pz >> 1], (px & 1) | ((py & 1) << 1) | ((pz & 1) << 2), real);
  };
  const int cx = ax[0].cell, cy = ax[1].cell, cz = ax[2].cell;
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      for (int k = 0; k < 2; ++k) gather(cx + i, cy + j, cz + k);
  const int ex = 2 - 2 * cx, ey = 2 - 2 * cy, ez = 2 - 2 * cz;
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) {
      gather(ex, cy + a, cz + b);
      gather(cx + a, ey, cz + b);
      gather(cx + a, cy + b, ez);
    }
  PhiGrad out;
  phiGradFromStencil(v, ax, out);
  out.outsideBand = (real & 1u) == 0;
  return out;
}

template <int L, bool D>
inline float SparseSdf::BasicAccessor<L, D>::nearestValue(float x, float y, float z) {
  const int li = int(std::floor(x + 0.5f)) - field_->lo_.x();
  const int lj = int(std::floor(y + 0.5f)) - field_->lo_.y();
  const int lk = int(std::floor(z + 0.5f)) - field_->lo_.z();
  unsigned real = 1;
  return valueOf(resolve(li >> 1, lj >> 1, lk >> 1), (li & 1) | ((lj & 1) << 1) | ((lk & 1) << 2), real);
}

inline bool SparseSdf::anyBlockStored(const Eigen::Vector3i& lo, const Eigen::Vector3i& hi) const {
  int b0[3], b1[3];
  for (int a = 0; a < 3; ++a) {
    b0[a] = std::max(0, lo[a] - lo_[a]) >> kBlockLog2;
    const int last = hi[a] - lo_[a];
    if (last < 0) return false;
    b1[a] = std::min(last >> kBlockLog2, blockDims_[a] - 1);
  }
  for (int bz = b0[2]; bz <= b1[2]; ++bz)
    for (int by = b0[1]; by <= b1[1]; ++by)
      for (int bx = b0[0]; bx <= b1[0]; ++bx)
        if (blockEntry(unsigned(bx), unsigned(by), unsigned(bz)) < kInsideTile) return true;
  return false;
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
  const uint16_t entry = blockEntry(unsigned(bx), unsigned(by), unsigned(bz));
  if (entry >= kInsideTile) {
    phi_vox = entry == kInsideTile ? -clamp_vox_ : clamp_vox_;
    return false;
  }
  const BlockHeader& h = headers_[entry];
  const int lx = li & (kBlock - 1), ly = lj & (kBlock - 1), lz = lk & (kBlock - 1);
  const int s = ((lx >> 1) | ((ly >> 1) << 1) | ((lz >> 1) << 2));
  const int plane_q = planeQ(h, lx, ly, lz);
  if (!(h.storedMask >> s & 1)) {
    // Every voxel of an unstored sub-brick lies beyond the band: extrapolate the block's plane,
    // kept on the right side of the band edge.
    const float plane = float(plane_q) * kStep_vox;
    phi_vox = (h.insideMask >> s & 1) ? std::clamp(plane, -clamp_vox_, -band_.interior_vox)
                                      : std::clamp(plane, band_.exterior_vox, clamp_vox_);
    return false;
  }
  const int8_t r = subBrickResiduals(h, unsigned(s))[(lx & 1) | ((ly & 1) << 1) | ((lz & 1) << 2)];
  if (r == kInvalidInside || r == kInvalidOutside) {
    phi_vox = r == kInvalidInside ? -clamp_vox_ : clamp_vox_;
    return false;
  }
  phi_vox = float(plane_q + r * (1 << h.residualShift)) * kStep_vox;
  return true;
}

}  // namespace avatar
