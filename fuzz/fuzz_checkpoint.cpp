// libFuzzer target: the checkpoint reader, restart_run(path) (src/sim/checkpoint.cpp): it opens
// the HDF5 file, parses the stored scene, builds the run of its mode (Simulation, or FluidRun for
// an SPH scene) and loads its state (spheres, particles, the run loop's sums). The input is written
// to a scratch file and loaded. The seeds in corpus/checkpoint/ are checkpoints written by `sphlub
// run ld_thinning --checkpoint-every N --stop-after N`.
//
// The HDF5 library itself is not instrumented (Debian's build): crashes inside it show up, but
// coverage feedback comes from sphlub's code only. Beyond the exception policy
// (fuzz_common.hpp) the target checks that no HDF5 object is left open after a load, failed or
// not (an id leaked on an error path keeps the file open, and the next H5Fopen of the same path
// would see the old file).
#include <hdf5.h>

#include <cstddef>
#include <cstdint>
#include <string>

#include "core/error.hpp"
#include "fuzz_common.hpp"
#include "io/file_seal.hpp"
#include "sim/checkpoint.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = sphlub_fuzz::scratch_path(".h5");
  sphlub_fuzz::write_scratch(path, data, size);
  // Sealed afresh (io/file_seal.hpp), so that the mutations reach the readers behind the
  // checksum gate instead of stopping at it. Without the gate libhdf5 itself can crash on
  // corrupt metadata (tests/data/hdf5_internal/): such findings are libhdf5's; in production
  // the seal refuses those files unread.
  try {
    sphlub::seal_file(path);
  } catch (const sphlub::InputError&) {
    return 0;  // shorter than a user block
  }
  sphlub_fuzz::expect_documented_errors([&] {
    auto run = sphlub::restart_run(path);
    (void)run;
  });
  const ssize_t open = H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL);
  if (open != 0)
    sphlub_fuzz::finding(std::to_string(open) +
                         " HDF5 object(s) still open after restart_run returned");
  return 0;
}
