#include "setup/packing.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include "core/constants.hpp"

namespace sphlub {

namespace {

// Uniform in [0, 1) from the top 53 bits: the same on every platform, unlike
// std::uniform_real_distribution whose algorithm is implementation-defined.
double uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

double sphere_volume(double r) {
  return 4.0 / 3.0 * kPi * r * r * r;
}

const char* axis_name(int k) {
  return k == 0 ? "x" : (k == 1 ? "y" : "z");
}

// Uniform grid of cells at least `min_width` wide over a region, items counting-sorted by cell.
// Two items closer than min_width (minimum image in periodic directions) lie in the same or in
// adjacent cells, so the up-to-27 neighbour cells of an item's cell hold all its neighbours.
class CellGrid {
 public:
  // lo/extent: the region per direction (periodic: [0, L)); positions outside a bounded region
  // are clamped into its edge cells, which keeps adjacency because clamping is 1-Lipschitz.
  void setup(const std::array<double, 3>& lo, const std::array<double, 3>& extent,
             const std::array<bool, 3>& periodic, double min_width, std::size_t n_items) {
    lo_ = lo;
    periodic_ = periodic;
    // Cap the cell count near the item count: a dilute system would otherwise allocate (and
    // scan) mostly empty cells.
    const double max_cells = 8.0 * static_cast<double>(n_items) + 27.0;
    double width = min_width;
    for (int attempt = 0; attempt < 64; ++attempt) {
      double total = 1.0;
      for (int k = 0; k < 3; ++k) {
        const double nk = std::floor(extent[k] / width);
        n_[k] = static_cast<int>(std::clamp(nk, 1.0, 1.0e6));
        total *= n_[k];
      }
      if (total <= max_cells) break;
      width *= std::cbrt(total / max_cells) * 1.01;
    }
    for (int k = 0; k < 3; ++k) inv_width_[k] = n_[k] / extent[k];
    start_.assign(static_cast<std::size_t>(n_[0]) * n_[1] * n_[2] + 1, 0);
  }

  int cell_count() const { return n_[0] * n_[1] * n_[2]; }

  std::array<int, 3> coords_of(const Vec3& p) const {
    std::array<int, 3> c{};
    for (int k = 0; k < 3; ++k) {
      const double s = std::floor((p[k] - lo_[k]) * inv_width_[k]);
      c[k] = static_cast<int>(std::clamp(s, 0.0, static_cast<double>(n_[k] - 1)));
    }
    return c;
  }
  int index(int cx, int cy, int cz) const { return (cz * n_[1] + cy) * n_[0] + cx; }

  void assign(const std::vector<Vec3>& x) {
    const std::size_t n = x.size();
    cell_of_.resize(n);
    order_.resize(n);
    std::fill(start_.begin(), start_.end(), 0);
    for (std::size_t i = 0; i < n; ++i) {
      const auto c = coords_of(x[i]);
      cell_of_[i] = index(c[0], c[1], c[2]);
      ++start_[cell_of_[i] + 1];
    }
    for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
    fill_ = start_;
    for (std::size_t i = 0; i < n; ++i) order_[fill_[cell_of_[i]]++] = static_cast<int>(i);
  }

  // Distinct neighbour cells (self included) of the cell with coordinates c.
  int neighbours(const std::array<int, 3>& c, std::array<int, 27>& out) const {
    std::array<std::array<int, 3>, 3> per{};
    std::array<int, 3> count{};
    for (int k = 0; k < 3; ++k) {
      for (int d = -1; d <= 1; ++d) {
        int ck = c[k] + d;
        if (periodic_[k]) {
          ck = (ck + n_[k]) % n_[k];
        } else if (ck < 0 || ck >= n_[k]) {
          continue;
        }
        // With 1 or 2 cells along k the offsets -1, 0, +1 repeat cells; visit each once.
        bool seen = false;
        for (int m = 0; m < count[k]; ++m) seen = seen || per[k][m] == ck;
        if (!seen) per[k][count[k]++] = ck;
      }
    }
    int m = 0;
    for (int a = 0; a < count[2]; ++a)
      for (int b = 0; b < count[1]; ++b)
        for (int e = 0; e < count[0]; ++e) out[m++] = index(per[0][e], per[1][b], per[2][a]);
    return m;
  }

  // Items of cell c: order()[begin(c) .. end(c)).
  int begin(int c) const { return start_[c]; }
  int end(int c) const { return start_[c + 1]; }
  const std::vector<int>& order() const { return order_; }
  const std::array<int, 3>& dims() const { return n_; }

 private:
  std::array<double, 3> lo_{}, inv_width_{};
  std::array<bool, 3> periodic_{};
  std::array<int, 3> n_{1, 1, 1};
  std::vector<int> start_, fill_, order_, cell_of_;
};

// Minimum image of a difference of two wrapped coordinates (|d| < L), cheaper than nearbyint.
inline double min_image_wrapped(double d, double length, double half) {
  if (d > half) return d - length;
  if (d < -half) return d + length;
  return d;
}

inline double wrap_into(double x, double length) {
  x -= length * std::floor(x / length);
  return x >= length ? 0.0 : x;  // round-off case x = L
}

}  // namespace

double volume_fraction(const Box& box, bool /*walls_z*/, int n, double radius) {
  return static_cast<double>(n) * sphere_volume(radius) / box.volume();
}

int sphere_count_for_phi(const Box& box, double phi, double radius) {
  if (!(radius > 0.0) || !std::isfinite(radius))
    throw PackingError(
        fmt::format("sphere count: radius = {} is not allowed: need 0 < radius", radius));
  if (!(phi >= 0.0) || !std::isfinite(phi))
    throw PackingError(fmt::format("sphere count: phi = {} is not allowed: need 0 <= phi", phi));
  const double n = std::nearbyint(phi * box.volume() / sphere_volume(radius));
  if (!(n <= static_cast<double>(std::numeric_limits<int>::max())))
    throw PackingError(fmt::format(
        "sphere count: phi = {} with radius {} in a box of volume {} needs {} spheres, more "
        "than the int maximum {}",
        phi, radius, box.volume(), n, std::numeric_limits<int>::max()));
  return static_cast<int>(n);
}

namespace {

// The centres sorted by cell (side ~cell, z slowest, x fastest; stable within a cell), so that
// spheres close in space are close in memory: pair loops then touch few cache lines (LAMMPS
// sorts its atoms by bin for the same reason, `atom_modify sort`).
std::vector<Vec3> spatial_order(const Box& box, std::vector<Vec3> x, double cell) {
  std::array<int, 3> nc{};
  for (int k = 0; k < 3; ++k) nc[k] = std::max(1, static_cast<int>(box.length[k] / cell));
  auto key = [&](const Vec3& p) {
    std::array<int, 3> c{};
    for (int k = 0; k < 3; ++k)
      c[k] = std::clamp(static_cast<int>(p[k] / box.length[k] * nc[k]), 0, nc[k] - 1);
    return (static_cast<long>(c[2]) * nc[1] + c[1]) * nc[0] + c[0];
  };
  std::vector<std::pair<long, std::size_t>> order(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) order[i] = {key(x[i]), i};
  std::stable_sort(order.begin(), order.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<Vec3> out(x.size());
  for (std::size_t k = 0; k < x.size(); ++k) out[k] = x[order[k].second];
  return out;
}

}  // namespace

PackingResult generate_packing(const Box& box_in, bool walls_z, int n, double radius,
                               double min_gap, std::uint64_t seed) {
  // ---- input checks: every message says what is allowed -------------------------------------
  if (n < 1)
    throw PackingError(fmt::format("packing: n = {} spheres is not allowed: need n >= 1", n));
  if (!(radius > 0.0) || !std::isfinite(radius))
    throw PackingError(
        fmt::format("packing: radius = {} is not allowed: need 0 < radius < inf", radius));
  if (!(min_gap >= 0.0) || !std::isfinite(min_gap))
    throw PackingError(
        fmt::format("packing: min_gap = {} is not allowed: need 0 <= min_gap < inf", min_gap));
  Box box = box_in;
  if (walls_z) box.periodic[2] = false;
  for (int k = 0; k < 3; ++k) {
    const double len = box.length[k];
    if (!(len > 0.0) || !std::isfinite(len))
      throw PackingError(fmt::format(
          "packing: box length L_{} = {} is not allowed: need 0 < L < inf", axis_name(k), len));
    if (box.periodic[k] && len < 2.0 * (2.0 * radius + min_gap))
      throw PackingError(fmt::format(
          "packing: periodic length L_{} = {} is below 2 (2 radius + min_gap) = {}: a sphere "
          "could then be within the contact distance of two images of another sphere, which the "
          "minimum-image gap check cannot see; need L_{} >= {}",
          axis_name(k), len, 2.0 * (2.0 * radius + min_gap), axis_name(k),
          2.0 * (2.0 * radius + min_gap)));
    if (!box.periodic[k] && len < 2.0 * (radius + min_gap))
      throw PackingError(fmt::format(
          "packing: bounded length L_{} = {} cannot hold a sphere of radius {} with gap {} to "
          "both faces; need L_{} >= 2 (radius + min_gap) = {}",
          axis_name(k), len, radius, min_gap, axis_name(k), 2.0 * (radius + min_gap)));
  }
  const double phi = volume_fraction(box, walls_z, n, radius);
  if (phi > kMaxPackingFraction + 1e-12)
    throw PackingError(fmt::format(
        "packing: phi = {:.6g} ({} spheres of radius {} in volume {:.6g}) cannot be packed: "
        "allowed 0 < phi <= {}",
        phi, n, radius, box.volume(), kMaxPackingFraction));

  // ---- set-up --------------------------------------------------------------------------------
  const double r_eff = radius + 0.5 * min_gap;  // non-overlap of r_eff spheres = gap >= min_gap
  constexpr double kInflate = 1e-3;             // push radius margin, see the header
  const double r_target = r_eff * (1.0 + kInflate);
  const double margin = 1e-9 * radius;  // so recomputed gaps are >= min_gap exactly
  const double accept_dist2 = std::pow(2.0 * radius + min_gap + margin, 2);
  std::array<double, 3> lo{}, hi{};  // allowed centre range per direction
  for (int k = 0; k < 3; ++k) {
    if (box.periodic[k]) {
      lo[k] = 0.0;
      hi[k] = box.length[k];
    } else {
      lo[k] = radius + min_gap + margin;
      hi[k] = box.length[k] - radius - min_gap - margin;
      if (hi[k] < lo[k]) lo[k] = hi[k] = 0.5 * box.length[k];
    }
  }

  std::mt19937_64 rng(seed);
  std::vector<Vec3> x(static_cast<std::size_t>(n));
  for (auto& p : x)
    for (int k = 0; k < 3; ++k) p[k] = lo[k] + uniform01(rng) * (hi[k] - lo[k]);
  for (auto& p : x)
    for (int k = 0; k < 3; ++k)
      if (box.periodic[k]) p[k] = wrap_into(p[k], box.length[k]);

  // Start the push radius where the packing is dilute, so that the first pushes are short.
  const double phi_eff = static_cast<double>(n) * sphere_volume(r_eff) / box.volume();
  const double phi_target = static_cast<double>(n) * sphere_volume(r_target) / box.volume();
  constexpr double kPhiStart = 0.4;
  double r_push = r_target * std::min(1.0, std::cbrt(kPhiStart / phi_target));

  CellGrid grid;
  std::array<double, 3> extent{};
  for (int k = 0; k < 3; ++k) extent[k] = box.length[k];
  grid.setup({0.0, 0.0, 0.0}, extent, box.periodic, 2.0 * r_target, x.size());

  // Iteration budget: generous against the O(100-1000) normally needed; stagnation at the
  // target radius (a jammed state) is detected sooner, below.
  constexpr int kMaxIterations = 20000;
  // Tuned on N = 100..10^4, phi = 0.3..0.55, walls or not, min_gap up to 0.05 radius.
  constexpr double kGrowFactor = 1.03;
  constexpr double kGrowWhenOverlapBelow = 0.1;  // of r_push
  // Push each overlapping pair 1.85 x half its overlap: pairs end separated rather than just
  // touching, so neighbours do not immediately re-create the overlap; several times fewer
  // iterations than 1.0. At 2.0 and above the summed pushes of many contacts oscillate.
  constexpr double kOverRelax = 1.85;
  std::vector<Vec3> disp(x.size());
  std::vector<Vec3> xs(x.size());  // positions in cell order: contiguous neighbour scans
  std::array<double, 3> len{}, half{};
  for (int k = 0; k < 3; ++k) {
    len[k] = box.length[k];
    half[k] = 0.5 * box.length[k];
  }
  double energy_checkpoint = std::numeric_limits<double>::infinity();
  int stalled_since = 0;  // last iteration the push radius grew
  constexpr int kStallWindow = 2000;

  for (int iter = 1; iter <= kMaxIterations; ++iter) {
    grid.assign(x);
    const auto& order = grid.order();
    for (std::size_t s = 0; s < x.size(); ++s) xs[s] = x[static_cast<std::size_t>(order[s])];

    const double push_dist = 2.0 * r_push;
    const double push_dist2 = push_dist * push_dist;
    const bool at_target = r_push >= r_target;
    double max_overlap = 0.0, energy = 0.0, min_dist2 = std::numeric_limits<double>::infinity();
    bool violation = false;
    std::array<int, 27> nb{};
    const auto dims = grid.dims();
    for (int cz = 0; cz < dims[2]; ++cz)
      for (int cy = 0; cy < dims[1]; ++cy)
        for (int cx = 0; cx < dims[0]; ++cx) {
          const int c = grid.index(cx, cy, cz);
          if (grid.begin(c) == grid.end(c)) continue;
          const int m = grid.neighbours({cx, cy, cz}, nb);
          for (int s = grid.begin(c); s < grid.end(c); ++s) {
            const Vec3 xi = xs[static_cast<std::size_t>(s)];
            Vec3 di = Vec3::Zero();
            for (int q = 0; q < m; ++q) {
              for (int t = grid.begin(nb[q]); t < grid.end(nb[q]); ++t) {
                if (t == s) continue;
                const Vec3& xj = xs[static_cast<std::size_t>(t)];
                double d[3];
                for (int k = 0; k < 3; ++k) {
                  d[k] = xi[k] - xj[k];
                  if (box.periodic[k]) d[k] = min_image_wrapped(d[k], len[k], half[k]);
                }
                const double r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
                min_dist2 = std::min(min_dist2, r2);
                if (r2 >= push_dist2) continue;
                if (r2 < accept_dist2) violation = true;
                const double dist = std::sqrt(r2);
                const double overlap = push_dist - dist;
                max_overlap = std::max(max_overlap, overlap);
                energy += overlap * overlap;
                if (dist > 0.0) {
                  const double f = kOverRelax * 0.5 * overlap / dist;
                  di += Vec3(f * d[0], f * d[1], f * d[2]);
                } else {
                  // Coincident centres: any direction separates them; opposite for the two.
                  di[0] += (s < t ? 0.5 : -0.5) * overlap;
                }
              }
            }
            disp[static_cast<std::size_t>(order[static_cast<std::size_t>(s)])] = di;
          }
        }

    if (at_target && !violation) {
      PackingResult result;
      result.x = spatial_order(box, std::move(x), 2.0 * radius);
      result.phi = phi;
      result.iterations = iter;
      double gap = std::isfinite(min_dist2) ? std::sqrt(min_dist2) - 2.0 * radius
                                            : std::numeric_limits<double>::infinity();
      for (const auto& p : result.x)
        for (int k = 0; k < 3; ++k)
          if (!box.periodic[k]) gap = std::min({gap, p[k] - radius, box.length[k] - p[k] - radius});
      result.min_gap = gap;
      return result;
    }

    // Stagnation: a jammed (or nearly) state relaxes too slowly to finish within the budget,
    // so give up early with the reason rather than spin. Checked over windows of iterations
    // at a fixed push radius (the overlap energy only compares at equal radius).
    if (!at_target && max_overlap < kGrowWhenOverlapBelow * r_push) {
      r_push = std::min(r_push * kGrowFactor, r_target);
      stalled_since = iter;
      energy_checkpoint = std::numeric_limits<double>::infinity();
    } else if ((iter - stalled_since) % kStallWindow == 0) {
      if (energy > 0.5 * energy_checkpoint) {
        throw PackingError(fmt::format(
            "packing: jammed at phi = {:.6g} (effective phi with min_gap/2 added to the radius "
            "{:.6g}, reached {:.6g}): overlaps stopped decreasing after {} iterations; lower phi "
            "or min_gap",
            phi, phi_eff, phi_eff * std::pow(r_push / r_target, 3), iter));
      }
      energy_checkpoint = energy;
    }

    for (std::size_t i = 0; i < x.size(); ++i) {
      Vec3& p = x[i];
      p += disp[i];
      for (int k = 0; k < 3; ++k) {
        if (box.periodic[k]) {
          p[k] = wrap_into(p[k], len[k]);
        } else {
          // Mirror a crossing back inside rather than clamp onto the bound: clamping leaves
          // ~15% of the spheres pinned at exactly the minimum wall gap (a stiff start for
          // wall lubrication); mirroring leaves almost none and converges as fast. The clamp
          // catches a mirror past the other bound in a thin slab.
          if (p[k] < lo[k]) {
            p[k] = 2.0 * lo[k] - p[k];
          } else if (p[k] > hi[k]) {
            p[k] = 2.0 * hi[k] - p[k];
          }
          p[k] = std::clamp(p[k], lo[k], hi[k]);
        }
      }
    }
  }
  throw PackingError(fmt::format(
      "packing: did not converge within {} iterations at phi = {:.6g} (effective phi with "
      "min_gap/2 added to the radius {:.6g}); lower phi or min_gap",
      kMaxIterations, phi, phi_eff));
}

std::vector<std::pair<IndexPair, double>> find_overlaps(const Box& box, const std::vector<Vec3>& x,
                                                        const std::vector<double>& radius,
                                                        double tolerance, std::size_t max_pairs) {
  if (radius.size() != x.size())
    throw std::invalid_argument(
        fmt::format("find_overlaps: {} positions but {} radii", x.size(), radius.size()));
  for (std::size_t i = 0; i < x.size(); ++i)
    if (!x[i].allFinite() || !std::isfinite(radius[i]))
      throw std::invalid_argument(
          fmt::format("find_overlaps: sphere {} has a non-finite position or radius", i));
  std::vector<std::pair<IndexPair, double>> out;
  if (x.size() < 2) return out;
  double r_max = 0.0;
  for (double r : radius) r_max = std::max(r_max, r);
  // Overlap (gap < -tolerance) needs centre distance < r_i + r_j - tolerance <= cutoff.
  const double cutoff = std::max(2.0 * r_max - tolerance, 0.0);

  // Periodic directions: wrapped positions over [0, L). Bounded: the data's own range, since
  // loaded positions can lie anywhere.
  std::vector<Vec3> w(x.size());
  std::array<double, 3> lo{}, extent{};
  for (int k = 0; k < 3; ++k) {
    if (box.periodic[k]) {
      for (std::size_t i = 0; i < x.size(); ++i) w[i][k] = wrap_into(x[i][k], box.length[k]);
      lo[k] = 0.0;
      extent[k] = box.length[k];
    } else {
      double a = std::numeric_limits<double>::infinity(), b = -a;
      for (std::size_t i = 0; i < x.size(); ++i) {
        w[i][k] = x[i][k];
        a = std::min(a, x[i][k]);
        b = std::max(b, x[i][k]);
      }
      lo[k] = a;
      extent[k] = std::max(b - a, 1e-300);
    }
  }
  CellGrid grid;
  // The 1e-9 widening keeps pairs at exactly the cutoff out of reach of cell-boundary round-off.
  grid.setup(lo, extent, box.periodic, std::max(cutoff * (1.0 + 1e-9), 1e-300), x.size());
  grid.assign(w);
  const auto& order = grid.order();
  const auto dims = grid.dims();
  std::array<int, 27> nb{};
  for (int cz = 0; cz < dims[2] && out.size() < max_pairs; ++cz)
    for (int cy = 0; cy < dims[1] && out.size() < max_pairs; ++cy)
      for (int cx = 0; cx < dims[0] && out.size() < max_pairs; ++cx) {
        const int c = grid.index(cx, cy, cz);
        const int m = grid.neighbours({cx, cy, cz}, nb);
        for (int s = grid.begin(c); s < grid.end(c) && out.size() < max_pairs; ++s) {
          const int i = order[static_cast<std::size_t>(s)];
          for (int q = 0; q < m && out.size() < max_pairs; ++q) {
            for (int t = grid.begin(nb[q]); t < grid.end(nb[q]) && out.size() < max_pairs; ++t) {
              const int j = order[static_cast<std::size_t>(t)];
              if (j <= i) continue;  // each pair once: cells are distinct, stencil symmetric
              const auto ui = static_cast<std::size_t>(i), uj = static_cast<std::size_t>(j);
              const double gap = box.min_image(w[uj] - w[ui]).norm() - radius[ui] - radius[uj];
              if (gap < -tolerance) out.push_back({IndexPair{i, j}, gap});
            }
          }
        }
      }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  return out;
}

}  // namespace sphlub
