#pragma once
// The per-row kernels of the bilateral smoothing (include/rectatlas/pde/smoothing.h): float,
// one component per array (x, y, z apart), an inner loop along a chart row that the compiler
// vectorizes; a window offset is one more pass over the row.

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>

namespace rectatlas::pde::detail {

//! e^{−x} for x ≥ 0 (+∞ included), 0 from 80 on: 2^y = 2^i · 2^f with i = round(y) (the
//! float trick of adding 1.5 · 2^23, no conversion), f ∈ [−½, ½], 2^f by its Taylor polynomial
//! of degree 5 (relative error below 4·10⁻⁶), i added to the exponent bits. Branch free, so
//! that a row loop of it vectorizes; a weight, never a position.
inline float exp_neg(float x) {
  constexpr float kRound = 12582912.0F;  // 1.5 · 2^23
  const float y = std::min(x, 80.0F) * -1.44269504F;
  const float t = y + kRound;
  const std::int32_t i = std::bit_cast<std::int32_t>(t) - std::bit_cast<std::int32_t>(kRound);
  const float f = y - (t - kRound);
  float p = 1.3333558e-3F;
  p = p * f + 9.6181291e-3F;
  p = p * f + 5.5504109e-2F;
  p = p * f + 2.4022651e-1F;
  p = p * f + 6.9314718e-1F;
  p = p * f + 1.0F;
  const float r = std::bit_cast<float>(std::bit_cast<std::int32_t>(p) + i * (1 << 23));
  return x < 80.0F ? r : 0.0F;
}

// The row passes are compiled for AVX-512, AVX2 and the baseline, picked at load time (GCC's
// function multiversioning on x86-64). Floating-point contraction is off (ISO C++ mode) and the
// operations are IEEE's on every width, so every version gives the same bits.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__)
#define RECTATLAS_ROW_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define RECTATLAS_ROW_CLONES
#endif

//! Three float arrays: x, y and z of one slot each.
struct Xyz {
  float* x = nullptr;
  float* y = nullptr;
  float* z = nullptr;
};
struct ConstXyz {
  const float* x = nullptr;
  const float* y = nullptr;
  const float* z = nullptr;
};

//! The unit normals (p_{i+1} − p_{i−1}) × (p_{+stride} − p_{−stride}) of n slots from s (0 where
//! the cross product is).
RECTATLAS_ROW_CLONES inline void central_normals(ConstXyz p, std::size_t s, std::size_t n,
                                                 std::ptrdiff_t stride, Xyz out) {
  const float *px = p.x + s, *py = p.y + s, *pz = p.z + s;
  float *ox = out.x + s, *oy = out.y + s, *oz = out.z + s;
  for (std::size_t i = 0; i < n; ++i) {
    const auto e = static_cast<std::ptrdiff_t>(i) + 1, w = e - 2;
    const auto u = static_cast<std::ptrdiff_t>(i) + stride,
               d = static_cast<std::ptrdiff_t>(i) - stride;
    const float ax = px[e] - px[w], ay = py[e] - py[w], az = pz[e] - pz[w];
    const float bx = px[u] - px[d], by = py[u] - py[d], bz = pz[u] - pz[d];
    const float cx = ay * bz - az * by, cy = az * bx - ax * bz, cz = ax * by - ay * bx;
    const float len = std::sqrt(cx * cx + cy * cy + cz * cz);
    const float inv = len > 0.0F ? 1.0F / len : 0.0F;
    ox[i] = cx * inv;
    oy[i] = cy * inv;
    oz[i] = cz * inv;
  }
}

//! One window offset `off` (in slots) of the normal filter over n slots from s:
//! acc += W_c(|p − q|) W_n(|n − n_q|) n_q, ac = 1 / 2σ_c², an = 1 / 2σ_n².
RECTATLAS_ROW_CLONES inline void normal_pass(ConstXyz p, ConstXyz nrm, std::size_t s, std::size_t n,
                                             std::ptrdiff_t off, float ac, float an,
                                             float* __restrict ax, float* __restrict ay,
                                             float* __restrict az) {
  const float *px = p.x + s, *py = p.y + s, *pz = p.z + s;
  const float *nx = nrm.x + s, *ny = nrm.y + s, *nz = nrm.z + s;
  const float *qx = px + off, *qy = py + off, *qz = pz + off;
  const float *mx = nx + off, *my = ny + off, *mz = nz + off;
  for (std::size_t i = 0; i < n; ++i) {
    const float dx = qx[i] - px[i], dy = qy[i] - py[i], dz = qz[i] - pz[i];
    const float ex = mx[i] - nx[i], ey = my[i] - ny[i], ez = mz[i] - nz[i];
    const float w =
        exp_neg((dx * dx + dy * dy + dz * dz) * ac + (ex * ex + ey * ey + ez * ez) * an);
    ax[i] += w * mx[i];
    ay[i] += w * my[i];
    az[i] += w * mz[i];
  }
}

//! One window offset of the position filter: with t = |q − p| and h = n · (q − p),
//! sw += W_c(t) W_s(h), swh += W_c(t) W_s(h) h; as = 1 / 2σ_s².
RECTATLAS_ROW_CLONES inline void position_pass(ConstXyz p, ConstXyz nrm, std::size_t s,
                                               std::size_t n, std::ptrdiff_t off, float ac,
                                               float as, float* __restrict sw,
                                               float* __restrict swh) {
  const float *px = p.x + s, *py = p.y + s, *pz = p.z + s;
  const float *nx = nrm.x + s, *ny = nrm.y + s, *nz = nrm.z + s;
  const float *qx = px + off, *qy = py + off, *qz = pz + off;
  for (std::size_t i = 0; i < n; ++i) {
    const float dx = qx[i] - px[i], dy = qy[i] - py[i], dz = qz[i] - pz[i];
    const float h = nx[i] * dx + ny[i] * dy + nz[i] * dz;
    const float w = exp_neg((dx * dx + dy * dy + dz * dz) * ac + h * h * as);
    sw[i] += w;
    swh[i] += w * h;
  }
}

//! One window offset of the mid-normal update: with the height over the chord's mid-normal
//! h = ½ (n + n_q) · (q − p) (0 for any two points of a sphere, of a plane, and for a point of a
//! crease and a neighbour on one of its faces when n is that face's normal),
//! w = W_c(t) W_s(h) W_n(|n − n_q|): sw += w, swh += w h.
RECTATLAS_ROW_CLONES inline void plane_pass(ConstXyz p, ConstXyz nrm, std::size_t s, std::size_t n,
                                            std::ptrdiff_t off, float ac, float as, float an,
                                            float* __restrict sw, float* __restrict swh) {
  const float *px = p.x + s, *py = p.y + s, *pz = p.z + s;
  const float *nx = nrm.x + s, *ny = nrm.y + s, *nz = nrm.z + s;
  const float *qx = px + off, *qy = py + off, *qz = pz + off;
  const float *mx = nx + off, *my = ny + off, *mz = nz + off;
  for (std::size_t i = 0; i < n; ++i) {
    const float dx = qx[i] - px[i], dy = qy[i] - py[i], dz = qz[i] - pz[i];
    const float ex = mx[i] - nx[i], ey = my[i] - ny[i], ez = mz[i] - nz[i];
    const float h = 0.5F * ((mx[i] + nx[i]) * dx + (my[i] + ny[i]) * dy + (mz[i] + nz[i]) * dz);
    const float w = exp_neg((dx * dx + dy * dy + dz * dz) * ac + h * h * as +
                            (ex * ex + ey * ey + ez * ez) * an);
    sw[i] += w;
    swh[i] += w * h;
  }
}

}  // namespace rectatlas::pde::detail
