// Neighbour structure specialised for the SPH fluid (src/sph/fluid.hpp): particles sorted by
// cell, and a half list in compressed-row (CSR) form with 32-bit entries.
//
//   * Slots. At each build the particles are counting-sorted by cell (cells of width >= (r_c +
//     skin)/2, x-major); slot s holds particle order()[s] of the caller's numbering. The caller's
//     arrays keep their order; only the fluid's internal scratch lives in slot order.
//   * Rows. Row s lists every slot t > s whose minimum-image distance was below r_c + skin at the
//     build (each pair once). Rows are contiguous in entries() from offsets()[s] to
//     offsets()[s + 1]; within a row the slots increase, cell by cell, until group_rows()
//     reorders them.
//   * Entries. An entry packs the slot t (low 26 bits) and the periodic image of the pair (high 6
//     bits: n_k + 1 in {0, 1, 2} per direction, n_k = the number of box lengths that the build's
//     minimum image subtracted from y_s - y_t). shift(code) gives the vector -n L to add, so
//     r_st = y_s - y_t + shift(code) with no per-pair rounding.
//   * Positions. update() writes the current positions in slot order as y_s = ref_s + d_s, where
//     ref_s is the wrapped position at the build and d_s = min_image(x - ref_s) the displacement
//     since (|d_s| <= skin/2, else the list is rebuilt). A particle that the integrator wraps back
//     into the box between builds thus keeps a continuous y, and the image stored in its entries
//     stays right. Since |r| < r_c + skin <= L/2 for every listed pair, y_s - y_t + shift is the
//     minimum image separation (equal to Box::min_image up to the last bit).
//
// Kept while no pair that was not listed can have come within r_c, i.e. while every relative
// displacement since the build |d_s - d_t| stays below the skin for pairs that may now be that
// close. Sufficient tests, either of which keeps the list: max |d| < skin/2 (Verlet 1967; Allen &
// Tildesley, Computer Simulation of Liquids, 2nd ed., sec. 5.3), and the same test relative to a
// reference displacement per slab along z (slabs of width >= r_c, by the current z: a pair
// closer than r_c lies in one slab or two adjacent ones; the reference D_k is the centre of the
// box of the slab's displacements, e_k its half-diagonal; the list stays while
// e_k + e_k' + |D_k - D_k'| < skin for all equal or adjacent k, k'). The second lets the affine
// part of a shear flow between walls (displacements growing along z) drop out: the list then
// lasts while the neighbours' relative displacement stays below the skin, not the walls' own
// travel. A displacement of a quarter of a periodic box length rebuilds in any case. Also rebuilt
// when the particle count or the box changed, or on request: then every pair now closer than r_c
// is listed. Periodic directions need
// L >= 2 (r_c + skin) (std::invalid_argument otherwise), at most 2^26 particles.
//
// The build runs in parallel (OpenMP, when available) over blocks of cells, each block's rows
// appended in block order, so the list is the same for every thread count.
// Lengths in any unit (the fluid's).
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "core/box.hpp"
#include "core/types.hpp"

namespace sphlub {

class FluidNeighbors {
 public:
  static constexpr int kSlotBits = 26;
  static constexpr std::uint32_t kSlotMask = (std::uint32_t{1} << kSlotBits) - 1;
  // The code of a pair without image shift (n = 0 in every direction).
  static constexpr std::uint32_t kNoShiftCode = 1u | (1u << 2) | (1u << 4);

  FluidNeighbors(double cutoff, double skin);

  // Writes the current positions in slot order to y[stride * s + 0..2] (y must hold
  // stride * x.size() doubles; its other entries are left alone), rebuilding first if needed.
  // Returns true if rebuilt. The slot order may change at a rebuild only.
  bool update(const Box& box, const std::vector<Vec3>& x, double* y, std::size_t stride,
              bool force = false);

  std::size_t size() const { return order_.size(); }
  // order()[s]: the caller's index of the particle in slot s.
  const std::vector<std::int32_t>& order() const { return order_; }
  const std::vector<std::int64_t>& offsets() const { return offsets_; }
  const std::vector<std::uint32_t>& entries() const { return entries_; }
  static std::int32_t slot(std::uint32_t e) { return static_cast<std::int32_t>(e & kSlotMask); }
  static std::uint32_t code(std::uint32_t e) { return e >> kSlotBits; }
  // Image shifts indexed by code: shifts()[4 c + k] for direction k (entry 3 is 0), 64 codes.
  const double* shifts() const { return shift_.data(); }

  // Stable grouping of the rows: each row s is reordered so that its entries come in group order,
  // each group in its previous order. group(s, e, m, g) writes g[k] in [0, n_groups), the group
  // of entry e[k] of row s (m entries). ends (resized to n_groups * size()) gets the end of
  // group u of row s at ends[u * size() + s] (group u starts where u - 1 ends, group 0 at
  // offsets()[s]). Pairs and images are unchanged; the result does not depend on the thread
  // count. Lasts until the next rebuild. `group` is called concurrently (OpenMP), row by row.
  using RowGrouper =
      std::function<void(std::int32_t s, const std::uint32_t* e, std::int64_t m, std::uint8_t* g)>;
  void group_rows(int n_groups, const RowGrouper& group, std::vector<std::int64_t>& ends);

  // The wrapped positions of the last build in the caller's numbering (empty before the first
  // build). update(box, build_positions(), y, stride, true) rebuilds exactly this list (same
  // slots, rows and images), which is how a restarted run gets back the list it had.
  std::vector<Vec3> build_positions() const;
  // The wrapped position of slot s at the last build (r_st at the build = build_position(s) -
  // build_position(t) + shift(code)).
  Vec3 build_position(std::size_t s) const {
    const std::size_t n = order_.size();
    return Vec3(ref_[s], ref_[n + s], ref_[2 * n + s]);
  }

  double cutoff() const { return cutoff_; }
  double skin() const { return skin_; }
  std::size_t pairs() const { return entries_.size(); }
  std::size_t builds() const { return builds_; }
  std::size_t memory_bytes() const;

 private:
  double cutoff_, skin_;
  std::size_t builds_ = 0;
  Box box_at_build_;
  std::vector<std::int32_t> order_;
  std::vector<std::int64_t> offsets_;
  std::vector<std::uint32_t> entries_;
  std::vector<double> ref_;  // wrapped positions at the build, slot order: all x, all y, all z
  std::vector<std::int32_t> cell_start_;
  int slabs_ = 1;                 // slabs along z of the validity test (set at a build)
  std::vector<double> slab_box_;  // per thread and slab: min, max of the displacements

  // The slab test of update() over the per-thread slab boxes of `threads` threads.
  bool slabs_keep_list(const Box& box, int threads) const;
  alignas(32) std::array<double, 256> shift_{};

  void build(const Box& box, const std::vector<Vec3>& x);
};

}  // namespace sphlub
