// Cell-list construction of the Verlet list.
//
// The box is cut into n_k >= 1 cells per direction, each at least rc = cutoff + skin wide, so every
// pair in range sits in the same or adjacent cells. The spheres are counting-sorted by cell (a
// linked cell list flattened into contiguous slot ranges), with their wrapped positions copied
// into that order, so the candidates of a sphere are read from memory in a few contiguous runs
// whatever the sphere numbering is.
//
// Pairs come out grouped by i because the outer loop runs over i in increasing order and keeps
// only j > i; each i's run of j's (a handful) is then insertion-sorted.
//
// Minimum image: positions are wrapped into [0, L). In a periodic direction with >= 3 cells the
// image of a neighbour cell is known from the cell alone (only the cells across the boundary are
// shifted by +-L), so the inner loop needs no per-pair minimum image. With 1 or 2 cells the left
// and right neighbour are the same cell, the image depends on the pair, and a per-pair shift is
// applied in that direction. Both forms compute (x_j - x_i) -+ L exactly as Box::min_image does,
// so the pair set is bit-for-bit the one of the brute-force oracle for wrapped input.
#include "neighbor/verlet_list.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "neighbor/box_check.hpp"

namespace sphlub {

namespace {

constexpr double kPiLocal = 3.14159265358979323846;

// The cells next to (and including) cell c along one direction, each with the shift to add to a
// separation x_j - x_i so that it becomes the image adjacent to c.
struct Adjacent {
  int cell[3];
  double shift[3];
  int count = 0;
  void add(int c, double s) {
    cell[count] = c;
    shift[count] = s;
    ++count;
  }
};

// No repeats: in a periodic direction with n < 3, c - 1 and c + 1 name the same cell (or c itself)
// and visiting it twice would count its pairs twice; there the shift is left to the per-pair
// minimum image (shift 0).
Adjacent adjacent_cells(int c, int n, bool periodic, double length) {
  Adjacent a;
  if (periodic && n < 3) {
    for (int k = 0; k < n; ++k) a.add(k, 0.0);
    return a;
  }
  if (c > 0) {
    a.add(c - 1, 0.0);
  } else if (periodic) {
    a.add(n - 1, -length);  // x_j near L, x_i near 0: the image is x_j - L
  }
  a.add(c, 0.0);
  if (c < n - 1) {
    a.add(c + 1, 0.0);
  } else if (periodic) {
    a.add(0, +length);
  }
  return a;
}

// Tests slots [k0, k1) against sphere i and appends the hits (j > i, r^2 < rc^2) at `out`. Every
// candidate is stored and the cursor advances only on a hit, so the hit test is not a branch; the
// caller guarantees k1 - k0 free entries. kPairImage: apply the per-pair minimum image in the
// directions where len != 0 (half = +inf elsewhere).
template <bool kPairImage>
IndexPair* scan_range(int k0, int k1, const double* sx, const double* sy, const double* sz,
                      const std::int32_t* id, std::int32_t i, const double xi[3],
                      const double shift[3], const double len[3], const double half[3], double rc2,
                      IndexPair* out) {
  for (int k = k0; k < k1; ++k) {
    double dx = (sx[k] - xi[0]) + shift[0];
    double dy = (sy[k] - xi[1]) + shift[1];
    double dz = (sz[k] - xi[2]) + shift[2];
    if constexpr (kPairImage) {
      // Wrapped coordinates differ by less than L: at most one shift, written as arithmetic on
      // the comparisons so that it compiles without branches.
      dx -= len[0] * static_cast<double>((dx > half[0]) - (dx < -half[0]));
      dy -= len[1] * static_cast<double>((dy > half[1]) - (dy < -half[1]));
      dz -= len[2] * static_cast<double>((dz > half[2]) - (dz < -half[2]));
    }
    const std::int32_t j = id[k];
    *out = IndexPair{i, j};
    out += (dx * dx + dy * dy + dz * dz < rc2) & (j > i);
  }
  return out;
}

}  // namespace

void check_cutoff_and_skin(const char* who, double cutoff, double skin) {
  // Written as negations so that NaN is rejected too.
  if (!(cutoff > 0.0) || !std::isfinite(cutoff)) {
    std::ostringstream os;
    os << who << ": cutoff must be finite and > 0 (got " << cutoff << ")";
    throw std::invalid_argument(os.str());
  }
  if (!(skin >= 0.0) || !std::isfinite(skin)) {
    std::ostringstream os;
    os << who << ": skin must be finite and >= 0 (got " << skin << ")";
    throw std::invalid_argument(os.str());
  }
}

VerletList::VerletList(double cutoff, double skin) : cutoff_(cutoff), skin_(skin) {
  check_cutoff_and_skin("VerletList", cutoff, skin);
}

bool VerletList::update(const Box& box, const std::vector<Vec3>& x, bool force) {
  if (!force && !needs_rebuild(box, x)) return false;
  build(box, x);
  return true;
}

bool VerletList::needs_rebuild(const Box& box, const std::vector<Vec3>& x) const {
  if (builds_ == 0 || x.size() != x_at_build_.size()) return true;
  if (box.length != box_at_build_.length || box.periodic != box_at_build_.periodic) return true;
  // Through the minimum image, so a sphere that was wrapped back into the box since the build
  // counts only its true (small) displacement. Negated test: a NaN displacement rebuilds too.
  const double limit2 = 0.25 * skin_ * skin_;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!(box.min_image(x[i] - x_at_build_[i]).squaredNorm() <= limit2)) return true;
  }
  return false;
}

void VerletList::build(const Box& box, const std::vector<Vec3>& x) {
  const double rc = cutoff_ + skin_;
  // Validate everything before touching the state, so a throw leaves the old list intact.
  require_min_image_range(box, rc, "VerletList");
  if (x.size() > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max())) {
    throw std::invalid_argument("VerletList: more spheres than a 32-bit IndexPair can address");
  }
  const int n = static_cast<int>(x.size());

  // Cells per direction: as many as fit with width >= rc. A bounded direction that is degenerate
  // (L <= 0, non-finite, or narrower than rc) gets a single cell.
  std::int64_t nc[3];
  for (int k = 0; k < 3; ++k) {
    const double q = box.length[k] / rc;
    nc[k] = (q >= 1.0 && std::isfinite(q)) ? static_cast<std::int64_t>(std::min(q, 1.0e6)) : 1;
  }
  // A dilute system in a big box would otherwise allocate far more (empty) cells than spheres;
  // coarsening only widens cells, which stays correct.
  const std::int64_t max_cells = 2 * static_cast<std::int64_t>(n) + 64;
  while (nc[0] * nc[1] * nc[2] > max_cells) {
    const int k = static_cast<int>(std::max_element(nc, nc + 3) - nc);
    nc[k] = (nc[k] + 1) / 2;
  }
  const int ncx = static_cast<int>(nc[0]), ncy = static_cast<int>(nc[1]),
            ncz = static_cast<int>(nc[2]);
  double inv_width[3];
  for (int k = 0; k < 3; ++k) inv_width[k] = nc[k] == 1 ? 0.0 : nc[k] / box.length[k];

  // Cell coordinate along k. Clamped, because in a bounded direction a sphere may sit slightly
  // outside [0, L] (and a wrapped coordinate may round to L): the clamp is monotone, so spheres in
  // non-adjacent cells are still more than one cell width (>= rc) apart. NaN lands in cell 0.
  auto coord = [&](double xk, int k) {
    const double s = xk * inv_width[k];
    if (!(s >= 0.0)) return 0;
    return static_cast<int>(std::min(s, static_cast<double>(nc[k] - 1)));
  };
  auto cell_of = [&](const Vec3& p) {
    return (coord(p[0], 0) * ncy + coord(p[1], 1)) * ncz + coord(p[2], 2);
  };

  // Counting sort by cell: count, prefix-sum into each cell's first slot, then place (stable, so
  // a cell lists its spheres in increasing index). slot_ holds the cell index in between.
  const std::size_t ncells = static_cast<std::size_t>(nc[0] * nc[1] * nc[2]);
  cell_start_.assign(ncells + 1, 0);
  slot_.resize(x.size());
  sorted_id_.resize(x.size());
  sorted_x_.resize(3 * x.size());
  double* sx = sorted_x_.data();
  double* sy = sx + n;
  double* sz = sy + n;
  for (int i = 0; i < n; ++i) {
    slot_[i] = cell_of(box.wrap(x[i]));
    ++cell_start_[slot_[i] + 1];
  }
  for (std::size_t c = 0; c < ncells; ++c) cell_start_[c + 1] += cell_start_[c];
  for (int i = 0; i < n; ++i) {
    const int s = cell_start_[slot_[i]]++;  // advances to the next free slot of that cell
    slot_[i] = s;
    const Vec3 p = box.wrap(x[i]);
    sx[s] = p[0];
    sy[s] = p[1];
    sz[s] = p[2];
    sorted_id_[s] = i;
  }
  // Placing advanced every cell_start_[c] to the old cell_start_[c + 1]: shift back by one.
  for (std::size_t c = ncells; c > 0; --c) cell_start_[c] = cell_start_[c - 1];
  cell_start_[0] = 0;

  // pairs_ is sized (not just reserved) ahead of the write cursor during the build, because
  // scan_range stores every candidate, and trimmed at the end. Start from the expected count of a
  // uniform system plus margin so that the common case never grows mid-build.
  {
    const double volume = box.length.prod();
    double expected = 0.0;
    if (volume > 0.0 && std::isfinite(volume)) {
      const double all_pairs = 0.5 * n * (n - 1.0);
      const double frac = std::min(1.0, 4.0 / 3.0 * kPiLocal * rc * rc * rc / volume);
      expected = std::min(all_pairs, 1.2 * all_pairs * frac);
    }
    const std::size_t want = static_cast<std::size_t>(expected) + 1024;
    if (pairs_.size() < want) pairs_.resize(std::max(want, pairs_.capacity()));
  }

  // Per-pair minimum image only where the cell does not determine the image (periodic, < 3 cells).
  double len[3], half[3];
  bool pair_image = false;
  for (int k = 0; k < 3; ++k) {
    const bool ambiguous = box.periodic[k] && nc[k] < 3;
    pair_image = pair_image || ambiguous;
    len[k] = ambiguous ? box.length[k] : 0.0;
    half[k] = ambiguous ? 0.5 * box.length[k] : std::numeric_limits<double>::infinity();
  }
  const double rc2 = rc * rc;
  const int* start = cell_start_.data();
  const std::int32_t* id = sorted_id_.data();
  std::size_t count = 0;

  for (std::int32_t i = 0; i < n; ++i) {
    const int si = slot_[i];
    const double xi[3] = {sx[si], sy[si], sz[si]};
    const Adjacent ax = adjacent_cells(coord(xi[0], 0), ncx, box.periodic[0], box.length[0]);
    const Adjacent ay = adjacent_cells(coord(xi[1], 1), ncy, box.periodic[1], box.length[1]);
    Adjacent az = adjacent_cells(coord(xi[2], 2), ncz, box.periodic[2], box.length[2]);
    // z-adjacent cells with consecutive indices and the same shift are consecutive in memory:
    // merge them into one slot range (one or two per (x, y) column instead of three cells).
    for (int u = 1; u < az.count; ++u) {  // sort by cell, at most 3 entries
      for (int v = u; v > 0 && az.cell[v - 1] > az.cell[v]; --v) {
        std::swap(az.cell[v - 1], az.cell[v]);
        std::swap(az.shift[v - 1], az.shift[v]);
      }
    }
    int zr_begin[3], zr_end[3], nzr = 0;
    double zr_shift[3];
    for (int c = 0; c < az.count; ++c) {
      if (nzr > 0 && zr_end[nzr - 1] == az.cell[c] && zr_shift[nzr - 1] == az.shift[c]) {
        ++zr_end[nzr - 1];
      } else {
        zr_begin[nzr] = az.cell[c];
        zr_end[nzr] = az.cell[c] + 1;
        zr_shift[nzr] = az.shift[c];
        ++nzr;
      }
    }

    const std::size_t run_begin = count;
    for (int a = 0; a < ax.count; ++a) {
      for (int b = 0; b < ay.count; ++b) {
        const int row = (ax.cell[a] * ncy + ay.cell[b]) * ncz;
        for (int r = 0; r < nzr; ++r) {
          const int k0 = start[row + zr_begin[r]], k1 = start[row + zr_end[r]];
          if (count + static_cast<std::size_t>(k1 - k0) > pairs_.size()) {
            pairs_.resize(std::max(2 * pairs_.size(), count + (k1 - k0)));
          }
          const double shift[3] = {ax.shift[a], ay.shift[b], zr_shift[r]};
          IndexPair* const out = pairs_.data() + count;
          IndexPair* const end =
              pair_image
                  ? scan_range<true>(k0, k1, sx, sy, sz, id, i, xi, shift, len, half, rc2, out)
                  : scan_range<false>(k0, k1, sx, sy, sz, id, i, xi, shift, len, half, rc2, out);
          count += static_cast<std::size_t>(end - out);
        }
      }
    }
    // The run for i holds a handful of entries gathered cell by cell: insertion sort on j.
    IndexPair* run = pairs_.data() + run_begin;
    const std::size_t m = count - run_begin;
    for (std::size_t u = 1; u < m; ++u) {
      const IndexPair p = run[u];
      std::size_t v = u;
      for (; v > 0 && run[v - 1].j > p.j; --v) run[v] = run[v - 1];
      run[v] = p;
    }
  }
  pairs_.resize(count);

  x_at_build_ = x;
  box_at_build_ = box;
  ++builds_;
}

std::size_t VerletList::memory_bytes() const {
  return sizeof(*this) + pairs_.capacity() * sizeof(IndexPair) +
         x_at_build_.capacity() * sizeof(Vec3) + sorted_x_.capacity() * sizeof(double) +
         (cell_start_.capacity() + slot_.capacity()) * sizeof(int) +
         sorted_id_.capacity() * sizeof(std::int32_t);
}

}  // namespace sphlub
