#include "avatar/dem/cluster_transform.h"

#include "avatar/vdb/avatar.h"

#include <algorithm>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace avatar {
namespace {
constexpr unsigned kRun = unsigned(Avatar::kClusterSize);
static_assert(kRun == 16, "transformCluster handles runs of 16 nodes (4 x 4 lanes)");

/// Distance (voxels) from y to the box [lo, hi]; 0 inside it.
float outsideBox_vox(const Eigen::Vector3f& y, const Eigen::Vector3f& lo,
                     const Eigen::Vector3f& hi) {
  return (lo - y).cwiseMax(y - hi).cwiseMax(0.f).norm();
}
}  // namespace

uint32_t transformClusterScalar(const int16_t* nodes, unsigned count, const ClusterCull& cull,
                                float* x, float* y, float* z) {
  const float reach2 = cull.reach * cull.reach;
  uint32_t keep = 0;
  for (unsigned i = 0; i < count; ++i) {
    const Eigen::Vector3f node =
        Eigen::Vector3f(nodes[i], nodes[kRun + i], nodes[2 * kRun + i]) * Avatar::kNodeStep_vox;
    const Eigen::Vector3f p = cull.rotation * node + cull.shift;
    x[i] = p.x();
    y[i] = p.y();
    z[i] = p.z();
    const bool culled = p.squaredNorm() > reach2 || (p.array() < cull.boxLo.array()).any() ||
                        (p.array() > cull.boxHi.array()).any();
    if (!culled) keep |= 1u << i;
  }
  return keep;
}

void clusterDistancesScalar(const Eigen::Vector4f* clusters, std::size_t count,
                            const ClusterCull& cull, float scale, float* far) {
  for (std::size_t c = 0; c < count; ++c) {
    const Eigen::Vector3f p = cull.rotation * clusters[c].head<3>() + cull.shift;
    far[c] = std::max(p.norm() - cull.reach, outsideBox_vox(p, cull.boxLo, cull.boxHi)) -
             scale * clusters[c].w();
  }
}

#if defined(__SSE2__)
// Intrinsics, not Eigen's packets: Eigen vectorises along a vector's coefficients (3 here, so
// not at all), and this needs four nodes per lane set plus a bit mask of the comparisons.
// The operations mirror Eigen's scalar ones exactly: the node scaled, each row of the product
// summed as r0 x + (r1 y + r2 z) (Eigen's unrolled reduction), then the shift; the squared norm
// as x^2 + (y^2 + z^2). IEEE arithmetic per lane is the scalar's, so the result is bit for bit,
// as long as neither side is contracted into fused multiply-adds: the default x86-64 target has
// none; a build with -march=native and -ffp-contract=fast may fuse the two differently.
namespace {
__m128 loadNodes(const int16_t* q) {
  const __m128i four = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(q));
  // Sign-extend int16 to int32: each value into the high half, then an arithmetic shift down.
  return _mm_mul_ps(_mm_cvtepi32_ps(_mm_srai_epi32(_mm_unpacklo_epi16(four, four), 16)),
                    _mm_set1_ps(Avatar::kNodeStep_vox));
}

__m128 row(const Eigen::Matrix3f& r, int i, __m128 nx, __m128 ny, __m128 nz, float shift) {
  const __m128 tail =
      _mm_add_ps(_mm_mul_ps(_mm_set1_ps(r(i, 1)), ny), _mm_mul_ps(_mm_set1_ps(r(i, 2)), nz));
  return _mm_add_ps(_mm_add_ps(_mm_mul_ps(_mm_set1_ps(r(i, 0)), nx), tail), _mm_set1_ps(shift));
}

/// std::max(a, b) lane by lane, NaN and signed zeros included: (a < b) ? b : a.
__m128 stdMax(__m128 a, __m128 b) { return _mm_max_ps(b, a); }

/// The cull's box, each bound in all four lanes.
struct BoxLanes {
  explicit BoxLanes(const ClusterCull& cull)
      : loX(_mm_set1_ps(cull.boxLo.x())),
        loY(_mm_set1_ps(cull.boxLo.y())),
        loZ(_mm_set1_ps(cull.boxLo.z())),
        hiX(_mm_set1_ps(cull.boxHi.x())),
        hiY(_mm_set1_ps(cull.boxHi.y())),
        hiZ(_mm_set1_ps(cull.boxHi.z())) {}
  __m128 loX, loY, loZ, hiX, hiY, hiZ;
};

__m128 squaredNorm(__m128 x, __m128 y, __m128 z) {
  return _mm_add_ps(_mm_mul_ps(x, x), _mm_add_ps(_mm_mul_ps(y, y), _mm_mul_ps(z, z)));
}
}  // namespace

uint32_t transformCluster(const int16_t* nodes, unsigned count, const ClusterCull& cull, float* x,
                          float* y, float* z) {
  const __m128 reach2 = _mm_set1_ps(cull.reach * cull.reach);
  const BoxLanes box(cull);
  uint32_t keep = 0;
  for (unsigned g = 0; g < kRun; g += 4) {
    const __m128 nx = loadNodes(nodes + g), ny = loadNodes(nodes + kRun + g),
                 nz = loadNodes(nodes + 2 * kRun + g);
    const __m128 px = row(cull.rotation, 0, nx, ny, nz, cull.shift.x());
    const __m128 py = row(cull.rotation, 1, nx, ny, nz, cull.shift.y());
    const __m128 pz = row(cull.rotation, 2, nx, ny, nz, cull.shift.z());
    _mm_storeu_ps(x + g, px);
    _mm_storeu_ps(y + g, py);
    _mm_storeu_ps(z + g, pz);
    const __m128 norm2 = squaredNorm(px, py, pz);
    // Culled where a comparison holds (false for NaN, as in the scalar's).
    __m128 culled = _mm_cmpgt_ps(norm2, reach2);
    culled = _mm_or_ps(culled, _mm_or_ps(_mm_cmplt_ps(px, box.loX), _mm_cmpgt_ps(px, box.hiX)));
    culled = _mm_or_ps(culled, _mm_or_ps(_mm_cmplt_ps(py, box.loY), _mm_cmpgt_ps(py, box.hiY)));
    culled = _mm_or_ps(culled, _mm_or_ps(_mm_cmplt_ps(pz, box.loZ), _mm_cmpgt_ps(pz, box.hiZ)));
    keep |= uint32_t(~_mm_movemask_ps(culled) & 0xF) << g;
  }
  // Lanes beyond the run's nodes (the last run's padding) are never kept.
  return count >= kRun ? keep : keep & ((1u << count) - 1u);
}
void clusterDistances(const Eigen::Vector4f* clusters, std::size_t count, const ClusterCull& cull,
                      float scale, float* far) {
  const __m128 reach = _mm_set1_ps(cull.reach), zero = _mm_setzero_ps();
  const BoxLanes box(cull);
  std::size_t c = 0;
  for (; c + 4 <= count; c += 4) {
    // Four runs' centre x, y, z and radius, one register each.
    __m128 cx = _mm_loadu_ps(clusters[c].data()), cy = _mm_loadu_ps(clusters[c + 1].data()),
           cz = _mm_loadu_ps(clusters[c + 2].data()), w = _mm_loadu_ps(clusters[c + 3].data());
    _MM_TRANSPOSE4_PS(cx, cy, cz, w);
    const __m128 px = row(cull.rotation, 0, cx, cy, cz, cull.shift.x());
    const __m128 py = row(cull.rotation, 1, cx, cy, cz, cull.shift.y());
    const __m128 pz = row(cull.rotation, 2, cx, cy, cz, cull.shift.z());
    const __m128 sphere = _mm_sub_ps(_mm_sqrt_ps(squaredNorm(px, py, pz)), reach);
    // outsideBox_vox: per axis max(max(lo - p, p - hi), 0), then the norm.
    const __m128 dx = stdMax(stdMax(_mm_sub_ps(box.loX, px), _mm_sub_ps(px, box.hiX)), zero);
    const __m128 dy = stdMax(stdMax(_mm_sub_ps(box.loY, py), _mm_sub_ps(py, box.hiY)), zero);
    const __m128 dz = stdMax(stdMax(_mm_sub_ps(box.loZ, pz), _mm_sub_ps(pz, box.hiZ)), zero);
    const __m128 outside = _mm_sqrt_ps(squaredNorm(dx, dy, dz));
    _mm_storeu_ps(far + c, _mm_sub_ps(stdMax(sphere, outside), _mm_mul_ps(_mm_set1_ps(scale), w)));
  }
  clusterDistancesScalar(clusters + c, count - c, cull, scale, far + c);
}
#else
void clusterDistances(const Eigen::Vector4f* clusters, std::size_t count, const ClusterCull& cull,
                      float scale, float* far) {
  clusterDistancesScalar(clusters, count, cull, scale, far);
}

uint32_t transformCluster(const int16_t* nodes, unsigned count, const ClusterCull& cull, float* x,
                          float* y, float* z) {
  return transformClusterScalar(nodes, count, cull, x, y, z);
}
#endif

}  // namespace avatar
