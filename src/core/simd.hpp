// What the fluid's hand-vectorised code (sph/fluid_pairs.cpp, the list scan of
// neighbor/fluid_neighbors.cpp) shares: the instruction set chosen for the process, and the
// byte-shuffle table that compresses the set lanes of 4 32-bit lanes.
#pragma once
#include <cstdint>

namespace sphlub::simd {

// Lanes of doubles of the instruction set in use, chosen once per process: 8 where the CPU has
// AVX-512 (F, DQ, VL) with AVX2, FMA and POPCNT, 4 with AVX2 and FMA, else 2 (SSE2; the list
// scan then runs scalar). SPHLUB_FLUID_SIMD=4 in the environment caps it at 4, =2 or =0 at 2.
int width();

// shuffle[m]: the _mm_shuffle_epi8 control that moves the 32-bit lanes l with bit l of m set to
// the front, in order, and zeroes the rest; count[m]: how many there are.
struct Compress4Table {
  alignas(16) std::uint8_t shuffle[16][16];
  int count[16];
};
constexpr Compress4Table make_compress4_table() {
  Compress4Table t{};
  for (int mask = 0; mask < 16; ++mask) {
    int k = 0;
    for (int l = 0; l < 4; ++l) {
      if (((mask >> l) & 1) == 0) continue;
      for (int byte = 0; byte < 4; ++byte)
        t.shuffle[mask][4 * k + byte] = static_cast<std::uint8_t>(4 * l + byte);
      ++k;
    }
    for (int i = 4 * k; i < 16; ++i) t.shuffle[mask][i] = 0x80;  // zero
    t.count[mask] = k;
  }
  return t;
}
inline constexpr Compress4Table kCompress4 = make_compress4_table();

}  // namespace sphlub::simd
