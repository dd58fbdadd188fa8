// phi and grad phi at a point from the 3x3x3 voxel values around it.
//
// Why not the classic analytic gradient of the trilinear interpolant (8 corners)? It jumps across
// cell faces and gives 1.6 degrees mean normal error on a D = 23 voxel sphere
// (../shared/research/openvdb-facts.md). Here phi is trilinear in the cell that holds the point
// plus the quadratic term of each axis (exact for quadratic fields),
// and each gradient component is the central difference T(p + e/2) - T(p - e/2) of that trilinear
// interpolant, which reduces to the derivative of the 1-D quadratic through three neighbouring
// values, bilinearly blended across the other two axes. It is continuous across cell faces and
// needs only the 27 values of one 3x3x3 fetch. OpenVDB's BoxStencil offers value + gradient but
// with the trilinear gradient; tools::GradStencil works on voxel centres only.
#pragma once

#include <cmath>
#include <cstdint>

namespace avatar {

/// Result of one sample. phi in voxel units; grad is d(phi)/d(index), unit length for an SDF.
/// The 20 values used lie within 2.06 voxels of the point, so a sample is exact-band whenever
/// -interior + 2.06 <= phi <= exterior - 2.06; nearer the band edge it may use extrapolated
/// values, and is flagged.
struct PhiGrad {
  float phi = 0.f;
  float grad[3] = {0.f, 0.f, 0.f};
  /// true where the stencil reached past the stored band: phi is then only a bound (a clamped
  /// deep or far value), not a real depth, and grad is a rough direction.
  bool outsideBand = false;
};

/// Integer base of the 3x3x3 stencil along one axis and the fractional position in it.
struct StencilAxis {
  int base;     ///< index of the first of the three values
  float t;      ///< position relative to base, in [0.5, 1.5)
  int cell;     ///< 0 or 1: which of the two cells (base or base+1) holds the point
  float u;      ///< fractional position inside that cell, in [0, 1)
};

inline StencilAxis stencilAxis(float x) {
  const float fl = std::floor(x);
  const int i0 = static_cast<int>(fl);
  const float u = x - fl;
  StencilAxis a;
  a.base = u < 0.5f ? i0 - 1 : i0;
  a.cell = i0 - a.base;
  a.t = x - static_cast<float>(a.base);
  a.u = u;
  return a;
}

/// phi and grad from the stencil values V(i, j, k) at (base + i, base + j, base + k), i, j, k in
/// 0..2; only the 20 that the formulas use are read.
template <class Values>
__attribute__((always_inline)) inline void phiGradFromValues(const Values& V, const StencilAxis ax[3], PhiGrad& out) {
  const int cx = ax[0].cell, cy = ax[1].cell, cz = ax[2].cell;
  const float ux = ax[0].u, uy = ax[1].u, uz = ax[2].u;
  // phi: trilinear in the cell that holds the point (corrected below).
  float c[2][2];
  for (int j = 0; j < 2; ++j)
    for (int k = 0; k < 2; ++k)
      c[j][k] = V(cx, cy + j, cz + k) + ux * (V(cx + 1, cy + j, cz + k) - V(cx, cy + j, cz + k));
  const float c0 = c[0][0] + uy * (c[1][0] - c[0][0]);
  const float c1 = c[0][1] + uy * (c[1][1] - c[0][1]);
  out.phi = c0 + uz * (c1 - c0);
  // Gradient: quadratic derivative along the axis, bilinear across the other two.
  const float sx = ax[0].t - 0.5f, sy = ax[1].t - 0.5f, sz = ax[2].t - 0.5f;
  float gx[2][2], gy[2][2], gz[2][2];
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) {
      const float x0 = V(0, cy + a, cz + b), x1 = V(1, cy + a, cz + b), x2 = V(2, cy + a, cz + b);
      gx[a][b] = (x1 - x0) + sx * (x2 - 2.f * x1 + x0);
      const float y0 = V(cx + a, 0, cz + b), y1 = V(cx + a, 1, cz + b), y2 = V(cx + a, 2, cz + b);
      gy[a][b] = (y1 - y0) + sy * (y2 - 2.f * y1 + y0);
      const float z0 = V(cx + a, cy + b, 0), z1 = V(cx + a, cy + b, 1), z2 = V(cx + a, cy + b, 2);
      gz[a][b] = (z1 - z0) + sz * (z2 - 2.f * z1 + z0);
    }
  auto bilinear = [](const float g[2][2], float s, float t) {
    const float g0 = g[0][0] + s * (g[1][0] - g[0][0]);
    const float g1 = g[0][1] + s * (g[1][1] - g[0][1]);
    return g0 + t * (g1 - g0);
  };
  out.grad[0] = bilinear(gx, uy, uz);  // gx[a][b]: a along y, b along z
  out.grad[1] = bilinear(gy, ux, uz);  // gy[a][b]: a along x, b along z
  out.grad[2] = bilinear(gz, ux, uy);  // gz[a][b]: a along x, b along y
  // phi: add each axis's quadratic term, 0.5 d2 u (u - 1), the gap between the quadratic through
  // the three values and the chord of the cell. Trilinear phi alone reads a convex grain smaller
  // by about (1/8) sum(u(1-u)) / R voxel (0.016 voxel on a D = 46 sphere: 3 % of a 0.5-voxel
  // contact overlap); with the correction phi is exact for quadratic fields.
  float d2x[2][2], d2y[2][2], d2z[2][2];
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) {
      d2x[a][b] = V(2, cy + a, cz + b) - 2.f * V(1, cy + a, cz + b) + V(0, cy + a, cz + b);
      d2y[a][b] = V(cx + a, 2, cz + b) - 2.f * V(cx + a, 1, cz + b) + V(cx + a, 0, cz + b);
      d2z[a][b] = V(cx + a, cy + b, 2) - 2.f * V(cx + a, cy + b, 1) + V(cx + a, cy + b, 0);
    }
  out.phi += 0.5f * (ux * (ux - 1.f) * bilinear(d2x, uy, uz) + uy * (uy - 1.f) * bilinear(d2y, ux, uz) +
                     uz * (uz - 1.f) * bilinear(d2z, ux, uy));
}

/// phi and grad from the 27 values v[i][j][k] at (base + i, base + j, base + k).
inline void phiGradFromStencil(const float v[3][3][3], const StencilAxis ax[3], PhiGrad& out) {
  phiGradFromValues([&v](int i, int j, int k) { return v[i][j][k]; }, ax, out);
}

/// Samples any field that can return the value at an integer index (and whether it is a real,
/// stored value). Fetch: bool(int i, int j, int k, float& value). Only the 20 values the formulas
/// use are fetched: the 8 cell corners and, per axis, the 4 on the far side of the quadratic.
template <class Fetch>
inline PhiGrad sampleStencil(const Fetch& fetch, float x, float y, float z) {
  const StencilAxis ax[3] = {stencilAxis(x), stencilAxis(y), stencilAxis(z)};
  const int bx = ax[0].base, by = ax[1].base, bz = ax[2].base;
  const int cx = ax[0].cell, cy = ax[1].cell, cz = ax[2].cell;
  float v[3][3][3];
  bool stored = true;
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      for (int k = 0; k < 2; ++k)
        stored &= fetch(bx + cx + i, by + cy + j, bz + cz + k, v[cx + i][cy + j][cz + k]);
  const int ex = 2 - 2 * cx, ey = 2 - 2 * cy, ez = 2 - 2 * cz;  // the third value on each axis
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) {
      stored &= fetch(bx + ex, by + cy + a, bz + cz + b, v[ex][cy + a][cz + b]);
      stored &= fetch(bx + cx + a, by + ey, bz + cz + b, v[cx + a][ey][cz + b]);
      stored &= fetch(bx + cx + a, by + cy + b, bz + ez, v[cx + a][cy + b][ez]);
    }
  PhiGrad out;
  phiGradFromStencil(v, ax, out);
  out.outsideBand = !stored;
  return out;
}

}  // namespace avatar
