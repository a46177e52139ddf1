// SIMD pair passes of the SPH fluid (fluid_pairs.hpp). The pass bodies (fluid_pairs_impl.inc) are
// compiled three times: with the baseline instruction set (SSE2 on x86-64: 2 lanes), and in
// regions with `#pragma GCC target("avx2,fma")` (4 lanes) and
// `target("avx512f,avx512dq,avx512vl,...")` (8 lanes; clang: the same target attribute on each
// function). The widest the CPU has is used (SPHLUB_FLUID_SIMD=4 or 2 caps it). GCC contracts
// a*b+c into FMA where the target has it, and the lane count sets the order of the row sums, so
// the copies round differently (all within round-off of the formulas); the choice is fixed per
// process, so results repeat bit for bit run to run, and all thread counts use the same
// arithmetic.
//
// Gathers: a neighbour's packed data are two aligned 32-byte rows (y, p/d^2) and (v, 1/d); the
// image shift row (shift, 0) is subtracted from the first, and the kW rows are transposed into
// per-quantity vectors (AVX-512: rows paired in 512-bit registers, unpack + two-source permutes;
// AVX2: unpack + 128-bit permutes; SSE2: unpack of 16-byte halves).
#include "sph/fluid_pairs.hpp"

#include <cmath>
#include <cstddef>

#include "core/simd.hpp"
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

// The live entries of a chunk (bit l of `bits`: src[l] is live) to dst[0 .. count), in order,
// without branches; writes all W entries of dst (the dead ones after the live). Returns the count.
template <int W>
inline int compress_scalar(const std::uint32_t* src, unsigned bits, std::uint32_t* dst) {
  int m = 0;
  for (int l = 0; l < W; ++l) {
    dst[m] = src[l];
    m += static_cast<int>((bits >> l) & 1u);
  }
  return m;
}

#if SPHLUB_FLUID_X86

namespace sse2 {
constexpr int kW = 2;
inline int compress(const std::uint32_t* src, unsigned bits, std::uint32_t* dst) {
  return compress_scalar<kW>(src, bits, dst);
}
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
// kShift = false: the shifts are zero and not read.
template <bool kShift = true>
inline __m128d sub2(const double* p, const double* sh) {
  if constexpr (kShift) return _mm_sub_pd(_mm_loadu_pd(p), _mm_loadu_pd(sh));
  return _mm_loadu_pd(p);
}
template <bool kShift = true>
inline __m128d sub1(const double* p, const double* sh) {
  if constexpr (kShift) return _mm_sub_sd(_mm_load_sd(p), _mm_load_sd(sh));
  return _mm_load_sd(p);
}
template <bool kShift = true>
inline void gather_xyz(const double* const p[2], const double* const sh[2], vd& X, vd& Y, vd& Z) {
  const __m128d a0 = sub2<kShift>(p[0], sh[0]), a1 = sub2<kShift>(p[1], sh[1]);
  const __m128d b0 = sub1<kShift>(p[0] + 2, sh[0] + 2), b1 = sub1<kShift>(p[1] + 2, sh[1] + 2);
  X = _mm_unpacklo_pd(a0, a1);
  Y = _mm_unpackhi_pd(a0, a1);
  Z = _mm_unpacklo_pd(b0, b1);
}
template <bool kShift = true>
inline void gather_all(const double* const p[2], const double* const sh[2], vd& X, vd& Y, vd& Z,
                       vd& P, vd& VX, vd& VY, vd& VZ, vd& ID) {
  const __m128d a0 = sub2<kShift>(p[0], sh[0]), a1 = sub2<kShift>(p[1], sh[1]);
  const __m128d b0 = sub2<kShift>(p[0] + 2, sh[0] + 2), b1 = sub2<kShift>(p[1] + 2, sh[1] + 2);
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
// compress_scalar's contract by one byte shuffle (simd::kCompress4).
inline int compress(const std::uint32_t* src, unsigned bits, std::uint32_t* dst) {
  const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(src));
  const __m128i sh =
      _mm_load_si128(reinterpret_cast<const __m128i*>(simd::kCompress4.shuffle[bits]));
  _mm_storeu_si128(reinterpret_cast<__m128i*>(dst), _mm_shuffle_epi8(v, sh));
  return simd::kCompress4.count[bits];
}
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
template <bool kShift = true>  // false: the shifts are zero and not read
inline __m256d row(const double* p, const double* sh) {
  if constexpr (kShift) return _mm256_sub_pd(_mm256_loadu_pd(p), _mm256_loadu_pd(sh));
  return _mm256_loadu_pd(p);
}
template <bool kShift = true>
inline void gather_xyz(const double* const p[4], const double* const sh[4], vd& X, vd& Y, vd& Z) {
  const __m256d r0 = row<kShift>(p[0], sh[0]), r1 = row<kShift>(p[1], sh[1]),
                r2 = row<kShift>(p[2], sh[2]), r3 = row<kShift>(p[3], sh[3]);
  const __m256d t0 = _mm256_unpacklo_pd(r0, r1), t1 = _mm256_unpackhi_pd(r0, r1);
  const __m256d t2 = _mm256_unpacklo_pd(r2, r3), t3 = _mm256_unpackhi_pd(r2, r3);
  X = _mm256_permute2f128_pd(t0, t2, 0x20);
  Y = _mm256_permute2f128_pd(t1, t3, 0x20);
  Z = _mm256_permute2f128_pd(t0, t2, 0x31);
}
template <bool kShift = true>
inline void gather_all(const double* const p[4], const double* const sh[4], vd& X, vd& Y, vd& Z,
                       vd& P, vd& VX, vd& VY, vd& VZ, vd& ID) {
  transpose4(row<kShift>(p[0], sh[0]), row<kShift>(p[1], sh[1]), row<kShift>(p[2], sh[2]),
             row<kShift>(p[3], sh[3]), X, Y, Z, P);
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

#if defined(__clang__)
#pragma clang attribute push(__attribute__((target("avx512f,avx512dq,avx512vl,popcnt,avx2,fma"))), \
                             apply_to = function)
#else
#pragma GCC push_options
#pragma GCC target("avx512f,avx512dq,avx512vl,popcnt,avx2,fma")
// GCC 12's AVX-512 intrinsics (unpack, insert) pass an intentionally undefined source that
// -Wuninitialized reports as used; a false positive, silenced for this region only.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
namespace avx512 {
constexpr int kW = 8;
// compress_scalar's contract by one register compress (to a register, then stored: the
// compress-to-memory form is microcoded on some CPUs).
inline int compress(const std::uint32_t* src, unsigned bits, std::uint32_t* dst) {
  const __m256i v = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(src));
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(dst),
                      _mm256_maskz_compress_epi32(static_cast<__mmask8>(bits), v));
  return __builtin_popcount(bits);
}
typedef double vd __attribute__((vector_size(64)));
typedef long long vm __attribute__((vector_size(64)));
inline vd bcast(double x) {
  return _mm512_set1_pd(x);
}
inline vd vsqrt(vd v) {
  return _mm512_sqrt_pd(v);
}
inline unsigned lane_bits(vm m) {
  return static_cast<unsigned>(_mm512_movepi64_mask(reinterpret_cast<__m512i>(m)));
}
// Eight 4-double rows r_l (r[l] and r[l + 4] paired in one register: z_l = [r_l | r_{l+4}]) to
// their four columns c_k[l] = r_l[k]: unpack within 128-bit lanes, then one two-source permute
// per column.
inline void transpose8x4(__m512d z0, __m512d z1, __m512d z2, __m512d z3, vd& c0, vd& c1, vd& c2,
                         vd& c3) {
  const __m512d t0 = _mm512_unpacklo_pd(z0, z1), t1 = _mm512_unpackhi_pd(z0, z1);
  const __m512d t2 = _mm512_unpacklo_pd(z2, z3), t3 = _mm512_unpackhi_pd(z2, z3);
  const __m512i lo = _mm512_setr_epi64(0, 1, 8, 9, 4, 5, 12, 13);
  const __m512i hi = _mm512_setr_epi64(2, 3, 10, 11, 6, 7, 14, 15);
  c0 = _mm512_permutex2var_pd(t0, lo, t2);
  c1 = _mm512_permutex2var_pd(t1, lo, t3);
  c2 = _mm512_permutex2var_pd(t0, hi, t2);
  c3 = _mm512_permutex2var_pd(t1, hi, t3);
}
inline __m512d pair_rows(__m256d a, __m256d b) {  // [a | b]
  return _mm512_insertf64x4(_mm512_castpd256_pd512(a), b, 1);
}
template <bool kShift = true>  // false: the shifts are zero and not read
inline __m256d row(const double* p, const double* sh) {
  if constexpr (kShift) return _mm256_sub_pd(_mm256_loadu_pd(p), _mm256_loadu_pd(sh));
  return _mm256_loadu_pd(p);
}
template <bool kShift = true>
inline void gather4(const double* const p[8], const double* const sh[8], vd& c0, vd& c1, vd& c2,
                    vd& c3) {
  const auto r = [&](int l) { return row<kShift>(p[l], sh[l]); };
  transpose8x4(pair_rows(r(0), r(4)), pair_rows(r(1), r(5)), pair_rows(r(2), r(6)),
               pair_rows(r(3), r(7)), c0, c1, c2, c3);
}
template <bool kShift = true>
inline void gather_xyz(const double* const p[8], const double* const sh[8], vd& X, vd& Y, vd& Z) {
  vd unused;
  gather4<kShift>(p, sh, X, Y, Z, unused);
}
template <bool kShift = true>
inline void gather_all(const double* const p[8], const double* const sh[8], vd& X, vd& Y, vd& Z,
                       vd& P, vd& VX, vd& VY, vd& VZ, vd& ID) {
  gather4<kShift>(p, sh, X, Y, Z, P);
  const auto hi = [&](int l) { return _mm256_loadu_pd(p[l] + 4); };
  transpose8x4(pair_rows(hi(0), hi(4)), pair_rows(hi(1), hi(5)), pair_rows(hi(2), hi(6)),
               pair_rows(hi(3), hi(7)), VX, VY, VZ, ID);
}
// Lane by lane in order, so a repeated dst (the padding's dummy) is fine.
inline void scatter_sub(double* const dst[8], vd FX, vd FY, vd FZ) {
  const __m512d zero = _mm512_setzero_pd();
  const __m512d t0 = _mm512_unpacklo_pd(FX, FY), t1 = _mm512_unpackhi_pd(FX, FY);
  const __m512d t2 = _mm512_unpacklo_pd(FZ, zero), t3 = _mm512_unpackhi_pd(FZ, zero);
  const __m512i lo = _mm512_setr_epi64(0, 1, 8, 9, 2, 3, 10, 11);
  const __m512i hi = _mm512_setr_epi64(4, 5, 12, 13, 6, 7, 14, 15);
  const __m512d r02 = _mm512_permutex2var_pd(t0, lo, t2), r46 = _mm512_permutex2var_pd(t0, hi, t2);
  const __m512d r13 = _mm512_permutex2var_pd(t1, lo, t3), r57 = _mm512_permutex2var_pd(t1, hi, t3);
  const auto sub = [&](int l, __m256d f) {
    _mm256_storeu_pd(dst[l], _mm256_sub_pd(_mm256_loadu_pd(dst[l]), f));
  };
  sub(0, _mm512_castpd512_pd256(r02));
  sub(1, _mm512_castpd512_pd256(r13));
  sub(2, _mm512_extractf64x4_pd(r02, 1));
  sub(3, _mm512_extractf64x4_pd(r13, 1));
  sub(4, _mm512_castpd512_pd256(r46));
  sub(5, _mm512_castpd512_pd256(r57));
  sub(6, _mm512_extractf64x4_pd(r46, 1));
  sub(7, _mm512_extractf64x4_pd(r57, 1));
}
#include "sph/fluid_pairs_impl.inc"
}  // namespace avx512
#if defined(__clang__)
#pragma clang attribute pop
#else
#pragma GCC diagnostic pop
#pragma GCC pop_options
#endif

namespace {
enum class Isa { kSse2, kAvx2, kAvx512 };
const Isa kIsa = simd::width() == 8 ? Isa::kAvx512 : simd::width() == 4 ? Isa::kAvx2 : Isa::kSse2;
}  // namespace

#define SPHLUB_FLUID_DISPATCH(call) \
  switch (kIsa) {                   \
    case Isa::kAvx512:              \
      avx512::call;                 \
      break;                        \
    case Isa::kAvx2:                \
      avx2::call;                   \
      break;                        \
    default:                        \
      sse2::call;                   \
  }

void density_rows(const Rows& rows, const KernelCoeffs& k, int s_begin, int s_end, double* buf) {
  SPHLUB_FLUID_DISPATCH(density_rows_impl(rows, k, s_begin, s_end, buf))
}

void force_rows(const Rows& rows, const KernelCoeffs& k, double a, double b, int s_begin, int s_end,
                double* buf4) {
  SPHLUB_FLUID_DISPATCH(force_rows_impl(rows, k, a, b, s_begin, s_end, buf4))
}

void wall_rows(const Rows& rows, const KernelCoeffs& k, double a, double b,
               const std::int32_t* kind, const WallBc& bc, int s_begin, int s_end, double* buf4,
               double wall[6]) {
  SPHLUB_FLUID_DISPATCH(wall_rows_impl(rows, k, a, b, kind, bc, s_begin, s_end, buf4, wall))
}

void sphere_rows(const Rows& rows, const KernelCoeffs& k, double a, double b,
                 const std::int32_t* kind, const SphereBc& bc, int s_begin, int s_end, double* buf4,
                 double* torque) {
  SPHLUB_FLUID_DISPATCH(sphere_rows_impl(rows, k, a, b, kind, bc, s_begin, s_end, buf4, torque))
}

void rigid_rows(const Rows& rows, const KernelCoeffs& k, double a, double b,
                const std::int32_t* kind, const double* offset, int s_begin, int s_end,
                double* buf4, double wall[6], double* torque) {
  SPHLUB_FLUID_DISPATCH(
      rigid_rows_impl(rows, k, a, b, kind, offset, s_begin, s_end, buf4, wall, torque))
}

int simd_lanes() {
  return kIsa == Isa::kAvx512 ? 8 : kIsa == Isa::kAvx2 ? 4 : 2;
}

#else  // no x86 SIMD: the same passes, one lane at a time through GCC vector types of width 1

namespace generic {
constexpr int kW = 1;
inline int compress(const std::uint32_t* src, unsigned bits, std::uint32_t* dst) {
  return compress_scalar<kW>(src, bits, dst);
}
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
template <bool kShift = true>  // false: the shift is zero and not read
inline void gather_xyz(const double* const p[1], const double* const sh[1], vd& X, vd& Y, vd& Z) {
  X = vd{p[0][0]};
  Y = vd{p[0][1]};
  Z = vd{p[0][2]};
  if constexpr (kShift) {
    X -= sh[0][0];
    Y -= sh[0][1];
    Z -= sh[0][2];
  }
}
template <bool kShift = true>
inline void gather_all(const double* const p[1], const double* const sh[1], vd& X, vd& Y, vd& Z,
                       vd& P, vd& VX, vd& VY, vd& VZ, vd& ID) {
  gather_xyz<kShift>(p, sh, X, Y, Z);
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
