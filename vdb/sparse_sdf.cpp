#include "avatar/vdb/sparse_sdf.h"

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <bitset>
#include <cmath>
#include <stdexcept>
#include <string>

namespace avatar {

namespace {

int ceilDiv(int a, int b) { return (a + b - 1) / b; }

int subBrickOf(int lx, int ly, int lz) { return (lx >> 1) | ((ly >> 1) << 1) | ((lz >> 1) << 2); }

/// Band membership decided on the 1/256-voxel grid the values are stored on, so that encoding
/// a decoded field selects the same voxels.
bool inBand(float phi_vox, const BandWidth& band) {
  const long q = std::lround(double(phi_vox) * 256.0);
  return q >= -std::lround(double(band.interior_vox) * 256.0) && q <= std::lround(double(band.exterior_vox) * 256.0);
}

}  // namespace

/// The integer plane of one block: a weighted least-squares fit to its band voxels whose weights
/// grow where the residual is large (a few reweighting passes approach the min-max fit, so that
/// curved blocks keep their band residuals within 8 bits), then centred on the residual range.
SparseSdf::BlockHeader SparseSdf::fitPlane(const float v[4][4][4], const BandWidth& band) {
  std::vector<std::array<int, 3>> at;
  std::vector<double> value;
  for (int lz = 0; lz < kBlock; ++lz)
    for (int ly = 0; ly < kBlock; ++ly)
      for (int lx = 0; lx < kBlock; ++lx) {
        const float d = v[lx][ly][lz];
        if (inBand(d, band)) {
          at.push_back({lx, ly, lz});
          value.push_back(double(d) * 256.0);  // in 1/256 voxel, the decoder's unit
        }
      }
  BlockHeader h{};
  std::vector<double> weight(at.size(), 1.0);
  for (int pass = 0; pass < 4; ++pass) {
    // A mild pull of the slopes towards zero keeps blocks with only a few band voxels well posed
    // (an unconstrained slope could leave the 8-bit range).
    Eigen::Matrix4d normal = Eigen::Vector4d(1e-6, 0.5, 0.5, 0.5).asDiagonal();
    Eigen::Vector4d rhs = Eigen::Vector4d::Zero();
    for (std::size_t n = 0; n < at.size(); ++n) {
      const Eigen::Vector4d row(1.0, at[n][0] - 1.5, at[n][1] - 1.5, at[n][2] - 1.5);
      normal += weight[n] * row * row.transpose();
      rhs += weight[n] * value[n] * row;
    }
    const Eigen::Vector4d p = normal.ldlt().solve(rhs);  // value = p0 + p . (l - 1.5)
    h.base = int16_t(std::clamp(std::lround(p[0] / 2.0), -32767L, 32767L));
    for (int a = 0; a < 3; ++a) h.slope[a] = int8_t(std::clamp(std::lround(p[a + 1] / 2.0), -127L, 127L));
    double lo = 0.0, hi = 0.0;
    for (std::size_t n = 0; n < at.size(); ++n) {
      const double r = value[n] - double(planeQ(h, at[n][0], at[n][1], at[n][2]));
      lo = std::min(lo, r);
      hi = std::max(hi, r);
      weight[n] = 1.0 + std::pow(std::abs(r) / kMaxResidual, 6.0) * 50.0;
    }
    // Centre the residual range (base moves in steps of 2/256 voxel).
    h.base = int16_t(std::clamp(long(h.base) + std::lround((lo + hi) / 4.0), -32767L, 32767L));
    // Coarser residual units where the block is too curved for 1/256 voxel in 8 bits.
    h.residualShift = 0;
    while (h.residualShift < 4 && (hi - lo) / 2.0 > (kMaxResidual - 1) * double(1 << h.residualShift))
      ++h.residualShift;
    if ((hi - lo) / 2.0 <= kMaxResidual - 1) break;
  }
  return h;
}

SparseSdf SparseSdf::fromDense(const DenseSdf& dense, const BandWidth& band) {
  if (!(band.interior_vox > 0.f) || !(band.exterior_vox > 0.f))
    throw std::invalid_argument("SparseSdf: band widths must be positive voxel counts");
  SparseSdf f;
  f.band_ = band;
  // Stored values reach at most one sub-brick diagonal (sqrt(3) voxels) past the band.
  f.clamp_vox_ = std::ceil(std::max(band.interior_vox, band.exterior_vox) + 2.f);
  f.lo_ = dense.lo;
  f.blockDims_ = Eigen::Vector3i(ceilDiv(dense.dims.x(), kBlock), ceilDiv(dense.dims.y(), kBlock),
                                 ceilDiv(dense.dims.z(), kBlock));
  f.blockTable_.assign(static_cast<std::size_t>(f.blockDims_.prod()), kOutsideTile);

  auto denseValue = [&](int i, int j, int k) {
    return dense.contains(i, j, k) ? dense.at(i, j, k) : f.clamp_vox_;
  };
  float v[4][4][4];
  for (int bz = 0; bz < f.blockDims_.z(); ++bz)
    for (int by = 0; by < f.blockDims_.y(); ++by)
      for (int bx = 0; bx < f.blockDims_.x(); ++bx) {
        const int i0 = f.lo_.x() + bx * kBlock, j0 = f.lo_.y() + by * kBlock,
                  k0 = f.lo_.z() + bz * kBlock;
        uint8_t stored = 0, inside = 0;
        for (int lz = 0; lz < kBlock; ++lz)
          for (int ly = 0; ly < kBlock; ++ly)
            for (int lx = 0; lx < kBlock; ++lx) {
              const float d = denseValue(i0 + lx, j0 + ly, k0 + lz);
              if (!std::isfinite(d))
                throw std::invalid_argument("SparseSdf: the signed-distance values contain NaN or "
                                            "infinity at voxel (" +
                                            std::to_string(i0 + lx) + ", " +
                                            std::to_string(j0 + ly) + ", " +
                                            std::to_string(k0 + lz) + ")");
              v[lx][ly][lz] = d;
              const int s = subBrickOf(lx, ly, lz);
              if (d < 0.f) inside |= uint8_t(1u << s);
              if (inBand(d, band)) {
                stored |= uint8_t(1u << s);
              }
            }
        const std::size_t blockIndex =
            static_cast<std::size_t>(bx) +
            static_cast<std::size_t>(f.blockDims_.x()) *
                (static_cast<std::size_t>(by) + static_cast<std::size_t>(f.blockDims_.y()) * bz);
        if (stored == 0 && (inside == 0 || inside == 0xFF)) {
          f.blockTable_[blockIndex] = inside ? kInsideTile : kOutsideTile;
          continue;
        }
        if (f.headers_.size() >= kInsideTile || f.residuals_.size() / 8 + 8 > 0xFFFF)
          throw std::length_error(
              "SparseSdf: the grain needs more than 65,533 blocks or 65,535 sub-bricks; use a "
              "coarser voxel size (at most about 150 voxels across a grain)");
        const BlockHeader plane = fitPlane(v, band);
        BlockHeader h = plane;
        h.storedMask = stored;
        h.insideMask = inside;
        h.firstSubBrick = uint16_t(f.residuals_.size() / 8);
        for (int s = 0; s < 8; ++s) {
          if (!(stored >> s & 1)) continue;
          int8_t brick[8];
          for (int n = 0; n < 8; ++n) {
            const int lx = (s & 1) * 2 + (n & 1), ly = (s >> 1 & 1) * 2 + (n >> 1 & 1),
                      lz = (s >> 2 & 1) * 2 + (n >> 2 & 1);
            const long q = std::lround(double(v[lx][ly][lz]) * 256.0);
            const long plane_q = planeQ(h, lx, ly, lz);
            const long unit = 1L << h.residualShift;
            const long r = std::lround(double(q - plane_q) / double(unit));
            brick[n] = (r < -kMaxResidual || r > kMaxResidual)
                           ? (v[lx][ly][lz] < 0.f ? kInvalidInside : kInvalidOutside)
                           : int8_t(r);
          }
          f.residuals_.insert(f.residuals_.end(), brick, brick + 8);
        }
        f.blockTable_[blockIndex] = uint16_t(f.headers_.size());
        f.headers_.push_back(h);
      }
  f.headers_.shrink_to_fit();
  f.residuals_.shrink_to_fit();
  return f;
}

DenseSdf SparseSdf::toDense() const {
  DenseSdf d(lo_, voxelDims(), clamp_vox_);
  for (int k = 0; k < d.dims.z(); ++k)
    for (int j = 0; j < d.dims.y(); ++j)
      for (int i = 0; i < d.dims.x(); ++i) {
        float phi;
        // Only stored values are real; the rest keep just their sign.
        if (!value(lo_.x() + i, lo_.y() + j, lo_.z() + k, phi)) phi = phi < 0.f ? -clamp_vox_ : clamp_vox_;
        d.at(lo_.x() + i, lo_.y() + j, lo_.z() + k) = phi;
      }
  return d;
}

std::size_t SparseSdf::memoryBytes() const {
  return sizeof(*this) + blockTable_.capacity() * sizeof(uint16_t) +
         headers_.capacity() * sizeof(BlockHeader) + residuals_.capacity() * sizeof(int8_t);
}

bool SparseSdf::operator==(const SparseSdf& o) const {
  if (lo_ != o.lo_ || blockDims_ != o.blockDims_ || clamp_vox_ != o.clamp_vox_) return false;
  const DenseSdf a = toDense(), b = o.toDense();
  return a.values == b.values;
}

}  // namespace avatar

namespace avatar {

namespace {

constexpr uint32_t kSparseSdfMagic = 0x41534446;  // "ASDF"

template <class T>
void put(std::vector<uint8_t>& out, const T& value) {
  const auto* p = reinterpret_cast<const uint8_t*>(&value);
  out.insert(out.end(), p, p + sizeof(T));
}

struct ByteReader {
  const std::vector<uint8_t>& bytes;
  std::size_t pos = 0;
  template <class T>
  T get() {
    if (pos + sizeof(T) > bytes.size())
      throw std::runtime_error("sparse SDF data is truncated at byte " + std::to_string(pos));
    T value;
    std::copy(bytes.begin() + long(pos), bytes.begin() + long(pos + sizeof(T)),
              reinterpret_cast<uint8_t*>(&value));
    pos += sizeof(T);
    return value;
  }
};

}  // namespace

std::vector<uint8_t> SparseSdf::toBytes() const {
  std::vector<uint8_t> out;
  put(out, kSparseSdfMagic);
  for (int a = 0; a < 3; ++a) put(out, int32_t(lo_[a]));
  for (int a = 0; a < 3; ++a) put(out, int32_t(blockDims_[a]));
  put(out, band_.interior_vox);
  put(out, band_.exterior_vox);
  put(out, clamp_vox_);
  put(out, uint32_t(headers_.size()));
  put(out, uint32_t(residuals_.size()));
  for (uint16_t e : blockTable_) put(out, e);
  for (const BlockHeader& h : headers_) {
    put(out, h.base);
    for (int8_t s : h.slope) put(out, s);
    put(out, h.storedMask);
    put(out, h.insideMask);
    put(out, h.residualShift);
    put(out, h.firstSubBrick);
  }
  out.insert(out.end(), reinterpret_cast<const uint8_t*>(residuals_.data()),
             reinterpret_cast<const uint8_t*>(residuals_.data()) + residuals_.size());
  return out;
}

SparseSdf SparseSdf::fromBytes(const std::vector<uint8_t>& bytes) {
  ByteReader in{bytes};
  if (in.get<uint32_t>() != kSparseSdfMagic)
    throw std::runtime_error("sparse SDF data does not start with the avatar magic number");
  SparseSdf f;
  for (int a = 0; a < 3; ++a) f.lo_[a] = in.get<int32_t>();
  for (int a = 0; a < 3; ++a) f.blockDims_[a] = in.get<int32_t>();
  if ((f.blockDims_.array() <= 0).any() || f.blockDims_.cast<long>().prod() > (1L << 26))
    throw std::runtime_error("sparse SDF block dimensions are not plausible");
  f.band_.interior_vox = in.get<float>();
  f.band_.exterior_vox = in.get<float>();
  f.clamp_vox_ = in.get<float>();
  const uint32_t nHeaders = in.get<uint32_t>(), nResiduals = in.get<uint32_t>();
  if (nHeaders >= kInsideTile || nResiduals % 8 != 0)
    throw std::runtime_error("sparse SDF header or residual counts are inconsistent");
  f.blockTable_.resize(static_cast<std::size_t>(f.blockDims_.prod()));
  for (uint16_t& e : f.blockTable_) {
    e = in.get<uint16_t>();
    if (e < kInsideTile && e >= nHeaders)
      throw std::runtime_error("sparse SDF block table points past its headers");
  }
  f.headers_.resize(nHeaders);
  for (BlockHeader& h : f.headers_) {
    h.base = in.get<int16_t>();
    for (int8_t& s : h.slope) s = in.get<int8_t>();
    h.storedMask = in.get<uint8_t>();
    h.insideMask = in.get<uint8_t>();
    h.residualShift = in.get<uint8_t>();
    if (h.residualShift > 4) throw std::runtime_error("sparse SDF block header has an impossible residual unit");
    h.firstSubBrick = in.get<uint16_t>();
    if ((std::size_t(h.firstSubBrick) + std::bitset<8>(h.storedMask).count()) * 8 > nResiduals)
      throw std::runtime_error("sparse SDF block header points past its residuals");
  }
  f.residuals_.resize(nResiduals);
  for (int8_t& r : f.residuals_) r = in.get<int8_t>();
  if (in.pos != bytes.size()) throw std::runtime_error("sparse SDF data has trailing bytes");
  return f;
}

}  // namespace avatar
