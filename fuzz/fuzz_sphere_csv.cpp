// libFuzzer target: the CSV sphere reader, read_sphere_csv(path). The input is written to a
// scratch file and read back. Beyond the exception policy (fuzz_common.hpp) it checks what the
// reader promises: one entry per sphere in every array, finite values, radius > 0.
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "fuzz_common.hpp"
#include "io/sphere_files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = sphlub_fuzz::scratch_path(".csv");
  sphlub_fuzz::write_scratch(path, data, size);
  sphlub_fuzz::expect_documented_errors([&] {
    const sphlub::LoadedSpheres s = sphlub::read_sphere_csv(path);
    const std::size_t n = s.x.size();
    if (s.v.size() != n || s.omega.size() != n || s.radius.size() != n || !s.density.empty())
      sphlub_fuzz::finding("read_sphere_csv: arrays of different lengths");
    for (std::size_t i = 0; i < n; ++i) {
      if (!(s.radius[i] > 0.0) || !std::isfinite(s.radius[i]) || !s.x[i].allFinite() ||
          !s.v[i].allFinite() || !s.omega[i].allFinite())
        sphlub_fuzz::finding("read_sphere_csv: a sphere with a non-finite value or radius <= 0");
    }
  });
  return 0;
}
