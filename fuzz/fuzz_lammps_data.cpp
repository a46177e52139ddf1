// libFuzzer target: the LAMMPS data reader (atom_style sphere), read_lammps_data(path). The
// input is written to a scratch file and read back. Beyond the exception policy
// (fuzz_common.hpp) it checks what the reader promises: one entry per atom in every array,
// finite values, radius and density > 0, a box with lo < hi.
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "fuzz_common.hpp"
#include "io/sphere_files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = sphlub_fuzz::scratch_path(".data");
  sphlub_fuzz::write_scratch(path, data, size);
  sphlub_fuzz::expect_documented_errors([&] {
    const sphlub::LoadedSpheres s = sphlub::read_lammps_data(path);
    const std::size_t n = s.x.size();
    if (s.v.size() != n || s.omega.size() != n || s.radius.size() != n || s.density.size() != n)
      sphlub_fuzz::finding("read_lammps_data: arrays of different lengths");
    for (std::size_t i = 0; i < n; ++i) {
      if (!(s.radius[i] > 0.0) || !std::isfinite(s.radius[i]) || !(s.density[i] > 0.0) ||
          !std::isfinite(s.density[i]) || !s.x[i].allFinite() || !s.v[i].allFinite() ||
          !s.omega[i].allFinite())
        sphlub_fuzz::finding(
            "read_lammps_data: an atom with a non-finite value, or radius or "
            "density <= 0");
    }
    for (int k = 0; k < 3; ++k)
      if (!(s.box_lo[k] < s.box_hi[k])) sphlub_fuzz::finding("read_lammps_data: box lo >= hi");
  });
  return 0;
}
