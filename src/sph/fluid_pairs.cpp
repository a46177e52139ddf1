// SIMD pair passes of the SPH fluid (fluid_pairs.hpp). The pass bodies (fluid_pairs_impl.inc) are
// compiled twice: with the baseline instruction set (SSE2 on x86-64: 2 lanes) and, in a region
// with `#pragma GCC target("avx2,fma")` (clang: the same target attribute on each function), with
// 4 lanes; the AVX2 copy is used when the CPU has
// both. GCC contracts a*b+c into FMA where the target has it, so the two copies round
// differently (both within round-off of the formulas); the choice is fixed per process, so
// results repeat bit for bit run to run, and all thread counts use the same arithmetic.
//
// Gathers: a neighbour's packed data are two aligned 32-byte rows (y, p/d^2) and (v, 1/d); the
// image shift row (shift, 0) is subtracted from the first, and the kW rows are transposed into
// per-quantity vectors (AVX2: unpack + 128-bit permutes; SSE2: unpack of 16-byte halves).
#include "sph/fluid_pairs.hpp"

#include <cmath>
#include <cstddef>
#include <cstdlib>

#include "neighbor/fluid_neighbors.hpp"

#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__)) && defined(__SSE2__)
#define SPHLUB_FLUID_X86 1
#include <immintrin.h>
#else
#define SPHLUB_FLUID_X86 0
#endif

// The chunk bodies are lambdas: inlined into their row loops (GCC and clang would otherwise
// call the larger ones, the sphere pass's, out of line, with its live vectors spilled).
#define SPHLUB_INLINE __attribute__((always_inline))

namespace sphlub::fluid_pairs {

#if SPHLUB_FLUID_X86

namespace sse2 {
constexpr int kW = 2;
typedef double vd __attribute__((vector_size(16)));
typedef long long vm __attribute__((vector_size(16)));
inline vd bcast(double x) {
  return vd{x, x};
}
inline vd vsqrt(vd v) {
  return _mm_sqrt_pd(v);
}
inline unsigned lane_bits(vm m) {
  return static_cast<unsigned>(_mm_movemask_pd(reinterpret_cast<__m128d>(m)));
}
inline void gather_xyz(const double* const p[2], const double* const sh[2], vd& X, vd& Y, vd& Z) {
  const __m128d a0 = _mm_sub_pd(_mm_loadu_pd(p[0]), _mm_loadu_pd(sh[0]));
  const __m128d a1 = _mm_sub_pd(_mm_loadu_pd(p[1]), _mm_loadu_pd(sh[1]));
  const __m128d b0 = _mm_sub_sd(_mm_load_sd(p[0] + 2), _mm_load_sd(sh[0] + 2));
  const __m128d b1 = _mm_sub_sd(_mm_load_sd(p[1] + 2), _mm_load_sd(sh[1] + 2));
  X = _mm_unpacklo_pd(a0, a1);
  Y = _mm_unpackhi_pd(a0, a1);
  Z = _mm_unpacklo_pd(b0, b1);
}
inline void gather_all(const double* const p[2], const double* const sh[2], vd& X, vd& Y, vd& Z,
                       vd& P, vd& VX, vd& VY, vd& VZ, vd& ID) {
  const __m128d a0 = _mm_sub_pd(_mm_loadu_pd(p[0]), _mm_loadu_pd(sh[0]));
  const __m128d a1 = _mm_sub_pd(_mm_loadu_pd(p[1]), _mm_loadu_pd(sh[1]));
  const __m128d b0 = _mm_sub_pd(_mm_loadu_pd(p[0] + 2), _mm_loadu_pd(sh[0] + 2));
  const __m128d b1 = _mm_sub_pd(_mm_loadu_pd(p[1] + 2), _mm_loadu_pd(sh[1] + 2));
  const __m128d c0 = _mm_loadu_pd(p[0] + 4), c1 = _mm_loadu_pd(p[1] + 4);
  const __m128d d0 = _mm_loadu_pd(p[0] + 6), d1 = _mm_loadu_pd(p[1] + 6);
  X = _mm_unpacklo_pd(a0, a1);
  Y = _mm_unpackhi_pd(a0, a1);
  Z = _mm_unpacklo_pd(b0, b1);
  P = _mm_unpackhi_pd(b0, b1);
  VX = _mm_unpacklo_pd(c0, c1);
  VY = _mm_unpackhi_pd(c0, c1);
  VZ = _mm_unpacklo_pd(d0, d1);
  ID = _mm_unpackhi_pd(d0, d1);
}
// dst[l][0..2] -= (fx, fy, fz)[l], lane by lane (a repeated dst is fine); dst[l][3] is scratch
// (AVX2 subtracts 0 from it). Unaligned access: the buffers are plain std::vector<double>.
inline void scatter_sub(double* const dst[2], vd FX, vd FY, vd FZ) {
  const __m128d xy0 = _mm_unpacklo_pd(FX, FY), xy1 = _mm_unpackhi_pd(FX, FY);
  _mm_storeu_pd(dst[0], _mm_sub_pd(_mm_loadu_pd(dst[0]), xy0));
  _mm_store_sd(dst[0] + 2, _mm_sub_sd(_mm_load_sd(dst[0] + 2), FZ));
  _mm_storeu_pd(dst[1], _mm_sub_pd(_mm_loadu_pd(dst[1]), xy1));
  _mm_store_sd(dst[1] + 2, _mm_sub_sd(_mm_load_sd(dst[1] + 2), _mm_unpackhi_pd(FZ, FZ)));
}
#include "sph/fluid_pairs_impl.inc"
}  // namespace sse2

// GCC: a target region; clang ignores `#pragma GCC target`, so it gets the same attribute on every
// function of the region (the AVX2 intrinsics are allowed only in functions with that target)
#if defined(__clang__)
#pragma clang attribute push(__attribute__((target("avx2,fma"))), apply_to = function)
#else
#pragma GCC push_options
#pragma GCC target("avx2,fma")
#endif
namespace avx2 {
constexpr int kW = 4;
typedef double vd __attribute__((vector_size(32)));
typedef long long vm __attribute__((vector_size(32)));
inline vd bcast(double x) {
  return vd{x, x, x, x};
}
inline vd vsqrt(vd v) {
  return _mm256_sqrt_pd(v);
}
inline unsigned lane_bits(vm m) {
  return static_cast<unsigned>(_mm256_movemask_pd(reinterpret_cast<__m256d>(m)));
}
// 4 x 4 transpose: rows r_l -> columns.
inline void transpose4(__m256d r0, __m256d r1, __m256d r2, __m256d r3, vd& c0, vd& c1, vd& c2,
                       vd& c3) {
  const __m256d t0 = _mm256_unpacklo_pd(r0, r1), t1 = _mm256_unpackhi_pd(r0, r1);
  const __m256d t2 = _mm256_unpacklo_pd(r2, r3), t3 = _mm256_unpackhi_pd(r2, r3);
  c0 = _mm256_permute2f128_pd(t0, t2, 0x20);
  c1 = _mm256_permute2f128_pd(t1, t3, 0x20);
  c2 = _mm256_permute2f128_pd(t0, t2, 0x31);
  c3 = _mm256_permute2f128_pd(t1, t3, 0x31);
}
inline __m256d row(const double* p, const double* sh) {
  return _mm256_sub_pd(_mm256_loadu_pd(p), _mm256_loadu_pd(sh));
}
inline void gather_xyz(const double* const p[4], const double* const sh[4], vd& X, vd& Y, vd& Z) {
  const __m256d r0 = row(p[0], sh[0]), r1 = row(p[1], sh[1]), r2 = row(p[2], sh[2]),
                r3 = row(p[3], sh[3]);
  const __m256d t0 = _mm256_unpacklo_pd(r0, r1), t1 = _mm256_unpackhi_pd(r0, r1);
  const __m256d t2 = _mm256_unpacklo_pd(r2, r3), t3 = _mm256_unpackhi_pd(r2, r3);
  X = _mm256_permute2f128_pd(t0, t2, 0x20);
  Y = _mm256_permute2f128_pd(t1, t3, 0x20);
  Z = _mm256_permute2f128_pd(t0, t2, 0x31);
}
inline void gather_all(const double* const p[4], const double* const sh[4], vd& X, vd& Y, vd& Z,
                       vd& P, vd& VX, vd& VY, vd& VZ, vd& ID) {
  transpose4(row(p[0], sh[0]), row(p[1], sh[1]), row(p[2], sh[2]), row(p[3], sh[3]), X, Y, Z, P);
  transpose4(_mm256_loadu_pd(p[0] + 4), _mm256_loadu_pd(p[1] + 4), _mm256_loadu_pd(p[2] + 4),
             _mm256_loadu_pd(p[3] + 4), VX, VY, VZ, ID);
}
inline void scatter_sub(double* const dst[4], vd FX, vd FY, vd FZ) {
  vd f0, f1, f2, f3;
  transpose4(FX, FY, FZ, _mm256_setzero_pd(), f0, f1, f2, f3);
  _mm256_storeu_pd(dst[0], _mm256_sub_pd(_mm256_loadu_pd(dst[0]), f0));
  _mm256_storeu_pd(dst[1], _mm256_sub_pd(_mm256_loadu_pd(dst[1]), f1));
  _mm256_storeu_pd(dst[2], _mm256_sub_pd(_mm256_loadu_pd(dst[2]), f2));
  _mm256_storeu_pd(dst[3], _mm256_sub_pd(_mm256_loadu_pd(dst[3]), f3));
}
#include "sph/fluid_pairs_impl.inc"
}  // namespace avx2
#if defined(__clang__)
#pragma clang attribute pop
#else
#pragma GCC pop_options
#endif

namespace {
bool pick_avx2() {
  const char* env = std::getenv("SPHLUB_FLUID_SIMD");
  if (env != nullptr && std::atoi(env) == 2) return false;
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
}
const bool kUseAvx2 = pick_avx2();
}  // namespace

void density_rows(const Rows& rows, const KernelCoeffs& k, int s_begin, int s_end, double* buf) {
  if (kUseAvx2) {
    avx2::density_rows_impl(rows, k, s_begin, s_end, buf);
  } else {
    sse2::density_rows_impl(rows, k, s_begin, s_end, buf);
  }
}

void force_rows(const Rows& rows, const KernelCoeffs& k, double a, double b, int s_begin, int s_end,
                double* buf4) {
  if (kUseAvx2) {
    avx2::force_rows_impl(rows, k, a, b, s_begin, s_end, buf4);
  } else {
    sse2::force_rows_impl(rows, k, a, b, s_begin, s_end, buf4);
  }
}

void wall_rows(const Rows& rows, const KernelCoeffs& k, double a, double b,
               const std::int32_t* kind, const WallBc& bc, int s_begin, int s_end, double* buf4,
               double wall[6]) {
  if (kUseAvx2) {
    avx2::wall_rows_impl(rows, k, a, b, kind, bc, s_begin, s_end, buf4, wall);
  } else {
    sse2::wall_rows_impl(rows, k, a, b, kind, bc, s_begin, s_end, buf4, wall);
  }
}

void sphere_rows(const Rows& rows, const KernelCoeffs& k, double a, double b,
                 const std::int32_t* kind, const SphereBc& bc, int s_begin, int s_end, double* buf4,
                 double* torque) {
  if (kUseAvx2) {
    avx2::sphere_rows_impl(rows, k, a, b, kind, bc, s_begin, s_end, buf4, torque);
  } else {
    sse2::sphere_rows_impl(rows, k, a, b, kind, bc, s_begin, s_end, buf4, torque);
  }
}

void rigid_rows(const Rows& rows, const KernelCoeffs& k, double a, double b,
                const std::int32_t* kind, const double* offset, int s_begin, int s_end,
                double* buf4, double wall[6], double* torque) {
  if (kUseAvx2) {
    avx2::rigid_rows_impl(rows, k, a, b, kind, offset, s_begin, s_end, buf4, wall, torque);
  } else {
    sse2::rigid_rows_impl(rows, k, a, b, kind, offset, s_begin, s_end, buf4, wall, torque);
  }
}

int simd_lanes() {
  return kUseAvx2 ? 4 : 2;
}

#else  // no x86 SIMD: the same passes, one lane at a time through GCC vector types of width 1

namespace generic {
constexpr int kW = 1;
typedef double vd __attribute__((vector_size(8)));
typedef long long vm __attribute__((vector_size(8)));
inline vd bcast(double x) {
  return vd{x};
}
inline vd vsqrt(vd v) {
  return vd{std::sqrt(v[0])};
}
inline unsigned lane_bits(vm m) {
  return m[0] != 0 ? 1u : 0u;
}
inline void gather_xyz(const double* const p[1], const double* const sh[1], vd& X, vd& Y, vd& Z) {
  X = vd{p[0][0] - sh[0][0]};
  Y = vd{p[0][1] - sh[0][1]};
  Z = vd{p[0][2] - sh[0][2]};
}
inline void gather_all(const double* const p[1], const double* const sh[1], vd& X, vd& Y, vd& Z,
                       vd& P, vd& VX, vd& VY, vd& VZ, vd& ID) {
  gather_xyz(p, sh, X, Y, Z);
  P = vd{p[0][3]};
  VX = vd{p[0][4]};
  VY = vd{p[0][5]};
  VZ = vd{p[0][6]};
  ID = vd{p[0][7]};
}
inline void scatter_sub(double* const dst[1], vd FX, vd FY, vd FZ) {
  dst[0][0] -= FX[0];
  dst[0][1] -= FY[0];
  dst[0][2] -= FZ[0];
}
#include "sph/fluid_pairs_impl.inc"
}  // namespace generic

void density_rows(const Rows& rows, const KernelCoeffs& k, int s_begin, int s_end, double* buf) {
  generic::density_rows_impl(rows, k, s_begin, s_end, buf);
}
void force_rows(const Rows& rows, const KernelCoeffs& k, double a, double b, int s_begin, int s_end,
                double* buf4) {
  generic::force_rows_impl(rows, k, a, b, s_begin, s_end, buf4);
}
void wall_rows(const Rows& rows, const KernelCoeffs& k, double a, double b,
               const std::int32_t* kind, const WallBc& bc, int s_begin, int s_end, double* buf4,
               double wall[6]) {
  generic::wall_rows_impl(rows, k, a, b, kind, bc, s_begin, s_end, buf4, wall);
}
void sphere_rows(const Rows& rows, const KernelCoeffs& k, double a, double b,
                 const std::int32_t* kind, const SphereBc& bc, int s_begin, int s_end, double* buf4,
                 double* torque) {
  generic::sphere_rows_impl(rows, k, a, b, kind, bc, s_begin, s_end, buf4, torque);
}
void rigid_rows(const Rows& rows, const KernelCoeffs& k, double a, double b,
                const std::int32_t* kind, const double* offset, int s_begin, int s_end,
                double* buf4, double wall[6], double* torque) {
  generic::rigid_rows_impl(rows, k, a, b, kind, offset, s_begin, s_end, buf4, wall, torque);
}
int simd_lanes() {
  return 1;
}

#endif

}  // namespace sphlub::fluid_pairs
