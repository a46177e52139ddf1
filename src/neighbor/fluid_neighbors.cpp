// Build of the fluid's cell-sorted CSR half list (fluid_neighbors.hpp).
//
// Cells: n_k = floor(L_k / w) per direction with w >= (r_c + skin)/2, so a pair in range lies in
// cells at most two apart along each direction (two cells further apart are separated by at least
// two full widths >= r_c + skin): a 5 x 5 x 5 stencil, which holds ~2.3 times the particles of
// the range sphere against ~6.4 times for a 3 x 3 x 3 stencil of width r_c + skin. Bounded
// directions clip the stencil and clamp coordinates into the edge cells (a monotone map, so the
// argument holds); periodic directions with fewer than 5 cells visit each distinct cell once and
// the per-pair minimum image picks the image.
//
// Half list: cell c scans only the stencil cells with linear index >= c (within c itself, the
// slots after s), so each pair is tested once and lands in the row of its smaller slot. Every
// candidate is written and the cursor advances on a hit only (no branch on the distance test).
#include "neighbor/fluid_neighbors.hpp"

#include "core/simd.hpp"
#include "neighbor/box_check.hpp"
#include "neighbor/verlet_list.hpp"

#include <algorithm>
#if defined(__GNUC__) && defined(__x86_64__)
#include <immintrin.h>
#endif
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace sphlub {

namespace {

constexpr double kPiLocal = 3.14159265358979323846;
constexpr int kCellsPerBlock = 32;  // build work unit (rows appended in block order)

// Distinct cells within +-2 of c along one direction, ascending.
int stencil_1d(int c, int n, bool periodic, int out[5]) {
  int m = 0;
  for (int o = -2; o <= 2; ++o) {
    int q = c + o;
    if (periodic) {
      q = ((q % n) + n) % n;
    } else if (q < 0 || q >= n) {
      continue;
    }
    bool seen = false;
    for (int u = 0; u < m; ++u) seen = seen || out[u] == q;
    if (!seen) out[m++] = q;
  }
  std::sort(out, out + m);
  return m;
}

// The candidates t in [k0, k1) of a row's slot at (xi, yi, zi): appends the entry of each one
// within sqrt(rc2) (minimum image: n = round(d / L) for |d| < L, branch-free; 0 in bounded
// directions, where half = inf and len = 0) at out, which must hold k1 - k0 entries; returns the
// new end.
struct Scan {
  const double *sx, *sy, *sz;
  double half[3], len[3], rc2;
};

inline std::uint32_t entry(int t, int nx, int ny, int nz) {
  const std::uint32_t code = static_cast<std::uint32_t>(nx + 1) |
                             (static_cast<std::uint32_t>(ny + 1) << 2) |
                             (static_cast<std::uint32_t>(nz + 1) << 4);
  return static_cast<std::uint32_t>(t) | (code << FluidNeighbors::kSlotBits);
}

std::uint32_t* scan_scalar(const Scan& p, double xi, double yi, double zi, int k0, int k1,
                           std::uint32_t* out) {
  for (int t = k0; t < k1; ++t) {
    double dx = xi - p.sx[t], dy = yi - p.sy[t], dz = zi - p.sz[t];
    const int nx = (dx > p.half[0]) - (dx < -p.half[0]);
    const int ny = (dy > p.half[1]) - (dy < -p.half[1]);
    const int nz = (dz > p.half[2]) - (dz < -p.half[2]);
    dx -= nx * p.len[0];
    dy -= ny * p.len[1];
    dz -= nz * p.len[2];
    *out = entry(t, nx, ny, nz);
    out += (dx * dx + dy * dy + dz * dz < p.rc2);
  }
  return out;
}

#if defined(__GNUC__) && defined(__x86_64__)
// The same, 4 candidates at a time with AVX2 (no FMA: the same roundings as scan_scalar, so the
// same list on every CPU): the entries made in 64-bit lanes, packed to 32 bits, the accepted
// ones moved to the front and stored as 16 bytes (out has room: at most k1 - k0 entries are
// written past the accepted ones' end, within the row's candidates).
__attribute__((target("avx2,popcnt"))) std::uint32_t* scan_avx2(const Scan& p, double xi, double yi,
                                                                double zi, int k0, int k1,
                                                                std::uint32_t* out) {
  const __m256d X = _mm256_set1_pd(xi), Y = _mm256_set1_pd(yi), Z = _mm256_set1_pd(zi);
  const __m256d one = _mm256_set1_pd(1.0), rc2 = _mm256_set1_pd(p.rc2);
  __m256d hi[3], lo[3], len[3];
  for (int k = 0; k < 3; ++k) {
    hi[k] = _mm256_set1_pd(p.half[k]);
    lo[k] = _mm256_set1_pd(-p.half[k]);
    len[k] = _mm256_set1_pd(p.len[k]);
  }
  const __m256i ones = _mm256_set1_epi64x(1), step = _mm256_set1_epi64x(4);
  const __m256i pack = _mm256_setr_epi32(0, 2, 4, 6, 0, 0, 0, 0);
  __m256i slot = _mm256_setr_epi64x(k0, k0 + 1, k0 + 2, k0 + 3);
  int t = k0;
  for (; t + 4 <= k1; t += 4) {
    __m256d d[3] = {_mm256_sub_pd(X, _mm256_loadu_pd(p.sx + t)),
                    _mm256_sub_pd(Y, _mm256_loadu_pd(p.sy + t)),
                    _mm256_sub_pd(Z, _mm256_loadu_pd(p.sz + t))};
    __m256i code = _mm256_setzero_si256();
    for (int k = 0; k < 3; ++k) {
      const __m256d g = _mm256_cmp_pd(d[k], hi[k], _CMP_GT_OQ);
      const __m256d l = _mm256_cmp_pd(d[k], lo[k], _CMP_LT_OQ);
      const __m256d n = _mm256_sub_pd(_mm256_and_pd(g, one), _mm256_and_pd(l, one));
      d[k] = _mm256_sub_pd(d[k], _mm256_mul_pd(n, len[k]));
      // n + 1 = 1 + [g] - [l] = 1 - mask(g) + mask(l), masks all-ones (-1) where true
      const __m256i n1 =
          _mm256_add_epi64(_mm256_sub_epi64(ones, _mm256_castpd_si256(g)), _mm256_castpd_si256(l));
      code = _mm256_or_si256(code, _mm256_slli_epi64(n1, 2 * k));
    }
    const __m256d r2 =
        _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(d[0], d[0]), _mm256_mul_pd(d[1], d[1])),
                      _mm256_mul_pd(d[2], d[2]));
    const int in = _mm256_movemask_pd(_mm256_cmp_pd(r2, rc2, _CMP_LT_OQ));
    const __m256i e = _mm256_or_si256(slot, _mm256_slli_epi64(code, FluidNeighbors::kSlotBits));
    const __m128i e32 = _mm256_castsi256_si128(_mm256_permutevar8x32_epi32(e, pack));
    const __m128i shuf =
        _mm_load_si128(reinterpret_cast<const __m128i*>(simd::kCompress4.shuffle[in]));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(out), _mm_shuffle_epi8(e32, shuf));
    out += __builtin_popcount(static_cast<unsigned>(in));
    slot = _mm256_add_epi64(slot, step);
  }
  return scan_scalar(p, xi, yi, zi, t, k1, out);
}
// GCC 12's AVX-512 intrinsics pass an intentionally undefined source that -Wmaybe-uninitialized
// reports as used (a false positive), silenced for this function.
#if !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
// 8 candidates at a time with AVX-512: the image by masked add/subtract of L (the same values as
// d - n L for n in {-1, 0, 1}), r^2 by the rounding-mode forms of multiply and add (which the
// compiler does not contract into FMA), the entries compressed by mask: the same list.
__attribute__((target("avx512f,avx512vl,popcnt"))) std::uint32_t* scan_avx512(
    const Scan& p, double xi, double yi, double zi, int k0, int k1, std::uint32_t* out) {
  const __m512d X = _mm512_set1_pd(xi), Y = _mm512_set1_pd(yi), Z = _mm512_set1_pd(zi);
  const __m512d rc2 = _mm512_set1_pd(p.rc2);
  __m512d hi[3], lo[3], len[3];
  for (int k = 0; k < 3; ++k) {
    hi[k] = _mm512_set1_pd(p.half[k]);
    lo[k] = _mm512_set1_pd(-p.half[k]);
    len[k] = _mm512_set1_pd(p.len[k]);
  }
  const __m512i one = _mm512_set1_epi64(1), step = _mm512_set1_epi64(8);
  __m512i slot = _mm512_add_epi64(_mm512_set1_epi64(k0), _mm512_setr_epi64(0, 1, 2, 3, 4, 5, 6, 7));
  constexpr int kRound = _MM_FROUND_CUR_DIRECTION;
  int t = k0;
  for (; t + 8 <= k1; t += 8) {
    __m512d d[3] = {_mm512_sub_pd(X, _mm512_loadu_pd(p.sx + t)),
                    _mm512_sub_pd(Y, _mm512_loadu_pd(p.sy + t)),
                    _mm512_sub_pd(Z, _mm512_loadu_pd(p.sz + t))};
    __m512i code = _mm512_setzero_si512();
    for (int k = 0; k < 3; ++k) {
      const __mmask8 g = _mm512_cmp_pd_mask(d[k], hi[k], _CMP_GT_OQ);
      const __mmask8 l = _mm512_cmp_pd_mask(d[k], lo[k], _CMP_LT_OQ);
      d[k] = _mm512_mask_sub_pd(d[k], g, d[k], len[k]);
      d[k] = _mm512_mask_add_pd(d[k], l, d[k], len[k]);
      // n + 1 = 1 + [g] - [l]
      const __m512i n1 =
          _mm512_mask_sub_epi64(_mm512_mask_add_epi64(one, g, one, one), l, one, one);
      code = _mm512_or_si512(code, _mm512_slli_epi64(n1, 2 * k));
    }
    const __m512d r2 =
        _mm512_add_round_pd(_mm512_add_round_pd(_mm512_mul_round_pd(d[0], d[0], kRound),
                                                _mm512_mul_round_pd(d[1], d[1], kRound), kRound),
                            _mm512_mul_round_pd(d[2], d[2], kRound), kRound);
    const __mmask8 in = _mm512_cmp_pd_mask(r2, rc2, _CMP_LT_OQ);
    const __m512i e = _mm512_or_si512(slot, _mm512_slli_epi64(code, FluidNeighbors::kSlotBits));
    const __m256i e32 = _mm512_cvtepi64_epi32(e);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out), _mm256_maskz_compress_epi32(in, e32));
    out += __builtin_popcount(static_cast<unsigned>(in));
    slot = _mm512_add_epi64(slot, step);
  }
  return scan_avx2(p, xi, yi, zi, t, k1, out);
}
#if !defined(__clang__)
#pragma GCC diagnostic pop
#endif
#endif

std::uint32_t* scan(const Scan& p, double xi, double yi, double zi, int k0, int k1,
                    std::uint32_t* out) {
#if defined(__GNUC__) && defined(__x86_64__)
  // the instruction set of the fluid's pair passes (simd::width(); the list is the same in every
  // case)
  if (simd::width() == 8) return scan_avx512(p, xi, yi, zi, k0, k1, out);
  if (simd::width() == 4) return scan_avx2(p, xi, yi, zi, k0, k1, out);
#endif
  return scan_scalar(p, xi, yi, zi, k0, k1, out);
}

}  // namespace

FluidNeighbors::FluidNeighbors(double cutoff, double skin) : cutoff_(cutoff), skin_(skin) {
  check_cutoff_and_skin("FluidNeighbors", cutoff, skin);
}

bool FluidNeighbors::update(const Box& box, const std::vector<Vec3>& x, double* y,
                            std::size_t stride, bool force) {
  const std::int64_t n = static_cast<std::int64_t>(x.size());
  bool rebuild = force || builds_ == 0 || x.size() != order_.size() ||
                 box.length != box_at_build_.length || box.periodic != box_at_build_.periodic;
  if (!rebuild) {
    // Displacements d since the build (minimum image, so a particle wrapped back into the box
    // counts its true small displacement) and the current positions; per slab of the current z,
    // the box of the displacements (componentwise min and max: exact, so the decision is the
    // same for any thread count). Negated tests: NaN rebuilds.
    const double* rx = ref_.data();
    const double* ry = rx + n;
    const double* rz = ry + n;
    const int ns = slabs_;
    const double inv_w = ns > 1 ? ns / box.length[2] : 0.0;
    const bool periodic_z = box.periodic[2] && ns > 1;
    int nt = 1;
#ifdef _OPENMP
    nt = omp_get_max_threads();
#endif
    slab_box_.assign(static_cast<std::size_t>(nt) * ns * 6, 0.0);
    for (std::size_t k = 0; k < slab_box_.size(); k += 6) {
      for (int c = 0; c < 3; ++c) {
        slab_box_[k + c] = std::numeric_limits<double>::infinity();
        slab_box_[k + 3 + c] = -std::numeric_limits<double>::infinity();
      }
    }
    double d2max = 0.0;
    int far = 0;
    Vec3 far_limit = Vec3::Constant(std::numeric_limits<double>::infinity());
    for (int c = 0; c < 3; ++c)
      if (box.periodic[c]) far_limit[c] = 0.25 * box.length[c];
#pragma omp parallel reduction(max : d2max) reduction(| : far)
    {
      int t = 0;
#ifdef _OPENMP
      t = omp_get_thread_num();
#endif
      double* mine = slab_box_.data() + static_cast<std::size_t>(t) * ns * 6;
#pragma omp for schedule(static)
      for (std::int64_t s = 0; s < n; ++s) {
        const Vec3 r(rx[s], ry[s], rz[s]);
        const Vec3 d = box.min_image(x[order_[s]] - r);
        d2max = std::max(d2max, d.squaredNorm());
        far |= !(d.cwiseAbs().array() < far_limit.array()).all();
        double* ys = y + stride * s;
        ys[0] = r[0] + d[0];
        ys[1] = r[1] + d[1];
        ys[2] = r[2] + d[2];
        // the slab of the current z: wrapped when z is periodic, else clamped (either way two
        // particles closer than the slab width along z are in the same or adjacent slabs)
        double q = ys[2] * inv_w;
        if (periodic_z) q -= ns * std::floor(q / ns);
        const int k = q > 0.0 ? static_cast<int>(std::min(q, ns - 1.0)) : 0;
        double* bk = mine + 6 * k;
        for (int c = 0; c < 3; ++c) {
          bk[c] = std::min(bk[c], d[c]);
          bk[3 + c] = std::max(bk[3 + c], d[c]);
        }
      }
    }
    rebuild = far != 0 || !(d2max == d2max);
    if (!rebuild && !(4.0 * d2max <= skin_ * skin_)) rebuild = !slabs_keep_list(box, nt);
  }
  if (!rebuild) return false;
  build(box, x);
  const double* rx = ref_.data();
#pragma omp parallel for schedule(static)
  for (std::int64_t s = 0; s < n; ++s) {
    double* ys = y + stride * s;
    ys[0] = rx[s];
    ys[1] = rx[s + n];
    ys[2] = rx[s + 2 * n];
  }
  return true;
}

bool FluidNeighbors::slabs_keep_list(const Box& box, int threads) const {
  // per slab: reference D = the centre of its displacement box, e = its half-diagonal (every
  // displacement in the slab lies within e of D); empty slabs take no part
  const int ns = slabs_;
  std::vector<double> lo(3 * ns, std::numeric_limits<double>::infinity()),
      hi(3 * ns, -std::numeric_limits<double>::infinity());
  for (int t = 0; t < threads; ++t)
    for (int k = 0; k < ns; ++k)
      for (int c = 0; c < 3; ++c) {
        const double* bk = slab_box_.data() + (static_cast<std::size_t>(t) * ns + k) * 6;
        lo[3 * k + c] = std::min(lo[3 * k + c], bk[c]);
        hi[3 * k + c] = std::max(hi[3 * k + c], bk[3 + c]);
      }
  auto ref = [&](int k) {
    return Vec3(0.5 * (lo[3 * k] + hi[3 * k]), 0.5 * (lo[3 * k + 1] + hi[3 * k + 1]),
                0.5 * (lo[3 * k + 2] + hi[3 * k + 2]));
  };
  auto half = [&](int k) {
    return 0.5 *
           Vec3(hi[3 * k] - lo[3 * k], hi[3 * k + 1] - lo[3 * k + 1], hi[3 * k + 2] - lo[3 * k + 2])
               .norm();
  };
  auto empty = [&](int k) { return !(lo[3 * k] <= hi[3 * k]); };
  // the largest bound on |d_s - d_t| over pairs in the same or adjacent slabs (and across the
  // periodic z face)
  double worst = 0.0;
  for (int k = 0; k < ns; ++k) {
    if (empty(k)) continue;
    worst = std::max(worst, 2.0 * half(k));
    int next = k + 1;
    if (next == ns) {
      if (!box.periodic[2] || ns < 3) continue;
      next = 0;
    }
    if (empty(next)) continue;
    worst = std::max(worst, half(k) + half(next) + (ref(k) - ref(next)).norm());
  }
  return worst < skin_;
}

std::vector<Vec3> FluidNeighbors::build_positions() const {
  const std::size_t n = order_.size();
  std::vector<Vec3> out(n);
  for (std::size_t s = 0; s < n; ++s)
    out[static_cast<std::size_t>(order_[s])] = Vec3(ref_[s], ref_[n + s], ref_[2 * n + s]);
  return out;
}

void FluidNeighbors::build(const Box& box, const std::vector<Vec3>& x) {
  const double rc = cutoff_ + skin_;
  require_min_image_range(box, rc, "FluidNeighbors");
  if (x.size() > static_cast<std::size_t>(kSlotMask)) {
    throw std::invalid_argument("FluidNeighbors: more than 2^26 particles");
  }
  const int n = static_cast<int>(x.size());
  // slabs along z of width >= r_c for the validity test of update()
  const double nsz = box.length[2] / cutoff_;
  slabs_ = std::isfinite(nsz) && nsz >= 2.0 ? static_cast<int>(std::min(nsz, 1024.0)) : 1;

  // Cells per direction (width >= rc/2); degenerate bounded directions get one cell.
  std::int64_t nc[3];
  for (int k = 0; k < 3; ++k) {
    const double q = box.length[k] / (0.5 * rc);
    nc[k] = (q >= 1.0 && std::isfinite(q)) ? static_cast<std::int64_t>(std::min(q, 1.0e6)) : 1;
  }
  const std::int64_t max_cells = static_cast<std::int64_t>(n) + 64;
  while (nc[0] * nc[1] * nc[2] > max_cells) {
    const int k = static_cast<int>(std::max_element(nc, nc + 3) - nc);
    nc[k] = (nc[k] + 1) / 2;
  }
  const int ncx = static_cast<int>(nc[0]), ncy = static_cast<int>(nc[1]),
            ncz = static_cast<int>(nc[2]);
  double inv_width[3];
  for (int k = 0; k < 3; ++k) inv_width[k] = nc[k] == 1 ? 0.0 : nc[k] / box.length[k];
  auto coord = [&](double xk, int k) {
    const double s = xk * inv_width[k];
    if (!(s >= 0.0)) return 0;
    return static_cast<int>(std::min(s, static_cast<double>(nc[k] - 1)));
  };

  // Counting sort by cell (stable: a cell lists its particles in the caller's order).
  const int ncells = ncx * ncy * ncz;
  std::vector<std::int32_t> cell_of(n);
  std::vector<Vec3> wrapped(n);
  cell_start_.assign(static_cast<std::size_t>(ncells) + 1, 0);
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i) {
    wrapped[i] = box.wrap(x[i]);
    const Vec3& p = wrapped[i];
    cell_of[i] = (coord(p[0], 0) * ncy + coord(p[1], 1)) * ncz + coord(p[2], 2);
  }
  for (int i = 0; i < n; ++i) ++cell_start_[cell_of[i] + 1];
  for (int c = 0; c < ncells; ++c) cell_start_[c + 1] += cell_start_[c];
  order_.resize(n);
  ref_.resize(3 * static_cast<std::size_t>(n));
  double* sx = ref_.data();
  double* sy = sx + n;
  double* sz = sy + n;
  {
    std::vector<std::int32_t> next(cell_start_.begin(), cell_start_.end() - 1);
    for (int i = 0; i < n; ++i) {
      const int s = next[cell_of[i]]++;
      order_[s] = i;
      sx[s] = wrapped[i][0];
      sy[s] = wrapped[i][1];
      sz[s] = wrapped[i][2];
    }
  }
  std::vector<Vec3>().swap(wrapped);
  std::vector<std::int32_t>().swap(cell_of);

  // Image shift table: code = (n_x + 1) | (n_y + 1) << 2 | (n_z + 1) << 4, shift = -n L.
  shift_.fill(0.0);
  for (int c = 0; c < 64; ++c)
    for (int k = 0; k < 3; ++k) {
      const int nk = ((c >> (2 * k)) & 3) - 1;
      shift_[4 * c + k] = nk == 2 ? 0.0 : -nk * box.length[k];
    }

  double len[3], half[3];
  for (int k = 0; k < 3; ++k) {
    len[k] = box.periodic[k] ? box.length[k] : 0.0;
    half[k] = box.periodic[k] ? 0.5 * box.length[k] : std::numeric_limits<double>::infinity();
  }
  const double rc2 = rc * rc;
  const Scan scan_p{sx, sy, sz, {half[0], half[1], half[2]}, {len[0], len[1], len[2]}, rc2};

  // Reserve about the expected count once, so that the append rarely reallocates.
  {
    const double volume = box.length.prod();
    double expected = 0.0;
    if (volume > 0.0 && std::isfinite(volume)) {
      const double all = 0.5 * n * (n - 1.0);
      expected =
          std::min(all, 1.05 * all * std::min(1.0, 4.0 / 3.0 * kPiLocal * rc * rc * rc / volume));
    }
    const std::size_t want = static_cast<std::size_t>(expected) + 1024;
    if (entries_.capacity() < want) entries_.reserve(want);
  }
  entries_.clear();
  offsets_.assign(static_cast<std::size_t>(n) + 1, 0);
  const int nblocks = (ncells + kCellsPerBlock - 1) / kCellsPerBlock;
  const std::int32_t* start = cell_start_.data();

#pragma omp parallel
  {
    std::vector<std::uint32_t> local;
    std::vector<std::int64_t> row_len;
#pragma omp for ordered schedule(dynamic, 1)
    for (int b = 0; b < nblocks; ++b) {
      const int c0 = b * kCellsPerBlock, c1 = std::min(ncells, c0 + kCellsPerBlock);
      const int s_begin = start[c0], s_end = start[c1];
      row_len.assign(static_cast<std::size_t>(s_end - s_begin), 0);
      std::size_t cursor = 0;
      for (int c = c0; c < c1; ++c) {
        if (start[c] == start[c + 1]) continue;
        const int cx = c / (ncy * ncz), cy = (c / ncz) % ncy, cz = c % ncz;
        int ox[5], oy[5], oz[5];
        const int mx = stencil_1d(cx, ncx, box.periodic[0], ox);
        const int my = stencil_1d(cy, ncy, box.periodic[1], oy);
        const int mz = stencil_1d(cz, ncz, box.periodic[2], oz);
        // Stencil cells >= c as merged slot ranges (consecutive linear indices are contiguous).
        int rb[125], re[125], nr = 0;
        int cells[125], ncell = 0;
        for (int a = 0; a < mx; ++a)
          for (int e = 0; e < my; ++e)
            for (int f = 0; f < mz; ++f) {
              const int q = (ox[a] * ncy + oy[e]) * ncz + oz[f];
              if (q >= c) cells[ncell++] = q;
            }
        std::sort(cells, cells + ncell);
        for (int u = 0; u < ncell; ++u) {
          if (nr > 0 && re[nr - 1] == cells[u]) {
            ++re[nr - 1];
          } else {
            rb[nr] = cells[u];
            re[nr] = cells[u] + 1;
            ++nr;
          }
        }
        std::size_t ncand = 0;
        for (int r = 0; r < nr; ++r) ncand += static_cast<std::size_t>(start[re[r]] - start[rb[r]]);
        for (int s = start[c]; s < start[c + 1]; ++s) {
          if (local.size() < cursor + ncand) local.resize(2 * (cursor + ncand));
          const double xi = sx[s], yi = sy[s], zi = sz[s];
          const std::size_t row_begin = cursor;
          std::uint32_t* out = local.data() + cursor;
          for (int r = 0; r < nr; ++r) {
            const int k0 = r == 0 ? s + 1 : start[rb[r]];  // range 0 starts with cell c itself
            const int k1 = start[re[r]];
            out = scan(scan_p, xi, yi, zi, k0, k1, out);
          }
          cursor = static_cast<std::size_t>(out - local.data());
          row_len[s - s_begin] = static_cast<std::int64_t>(cursor - row_begin);
        }
      }
#pragma omp ordered
      {
        entries_.insert(entries_.end(), local.data(), local.data() + cursor);
        for (int s = s_begin; s < s_end; ++s) offsets_[s + 1] = offsets_[s] + row_len[s - s_begin];
      }
    }
  }
  // Keep the capacity near the size (a growth mid-build may have doubled it).
  if (entries_.capacity() > entries_.size() + entries_.size() / 8 + 4096) entries_.shrink_to_fit();

  box_at_build_ = box;
  ++builds_;
}

void FluidNeighbors::group_rows(int n_groups, const RowGrouper& group,
                                std::vector<std::int64_t>& ends) {
  const std::int64_t n = static_cast<std::int64_t>(order_.size());
  const std::size_t ng = static_cast<std::size_t>(n_groups);
  ends.resize(ng * order_.size());
#pragma omp parallel
  {
    std::vector<std::uint8_t> g;
    std::vector<std::uint32_t> out;
#pragma omp for schedule(static)
    for (std::int64_t s = 0; s < n; ++s) {
      const std::int64_t b = offsets_[s], m = offsets_[s + 1] - b;
      std::uint32_t* e = entries_.data() + b;
      g.resize(static_cast<std::size_t>(m));
      group(static_cast<std::int32_t>(s), e, m, g.data());
      // the groups present (most rows hold two or three)
      std::uint32_t present = 0;
      for (std::int64_t k = 0; k < m; ++k) present |= 1u << g[static_cast<std::size_t>(k)];
      if ((present & (present - 1)) == 0) {  // one group (or none): the row as it stands
        std::int64_t end = b;
        for (std::size_t u = 0; u < ng; ++u) {
          if ((present >> u) & 1u) end = b + m;
          ends[u * order_.size() + static_cast<std::size_t>(s)] = end;
        }
        continue;
      }
      // stable: one branch-free compaction per group present, in group order (each entry is
      // stored at the group's next position, which advances only for the group's entries; the
      // other stores are overwritten later or land in the spare last element)
      out.resize(static_cast<std::size_t>(m) + 1);
      std::int64_t pos = 0;
      for (std::size_t u = 0; u < ng; ++u) {
        if ((present >> u) & 1u) {
          for (std::int64_t k = 0; k < m; ++k) {
            out[static_cast<std::size_t>(pos)] = e[k];
            pos += g[static_cast<std::size_t>(k)] == u ? 1 : 0;
          }
        }
        ends[u * order_.size() + static_cast<std::size_t>(s)] = b + pos;
      }
      std::copy(out.begin(), out.begin() + m, e);
    }
  }
}

std::size_t FluidNeighbors::memory_bytes() const {
  return sizeof(*this) + order_.capacity() * sizeof(std::int32_t) +
         offsets_.capacity() * sizeof(std::int64_t) + entries_.capacity() * sizeof(std::uint32_t) +
         ref_.capacity() * sizeof(double) + cell_start_.capacity() * sizeof(std::int32_t) +
         slab_box_.capacity() * sizeof(double);
}

}  // namespace sphlub
