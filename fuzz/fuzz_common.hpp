// Shared by the libFuzzer targets of fuzz/: the scratch file a reader is pointed at, and the
// policy on exceptions. A target returns normally when the code under test rejects its input with
// one of the project's documented errors (InputError for bad input, SimulationError for a state
// the simulation cannot start from); any other exception leaves LLVMFuzzerTestOneInput, reaches
// std::terminate and is reported by libFuzzer as a crash, as are sanitizer reports and aborts.
#pragma once
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "core/error.hpp"

namespace sphlub_fuzz {

// One file per process (libFuzzer's -fork/-jobs run several), on tmpfs when /dev/shm exists so
// that writing each input costs no disk traffic; removed at a normal exit (a crash leaves it).
// `suffix` gives the extension readers may check. SPHLUB_FUZZ_TMPDIR overrides the folder.
inline std::string& scratch_storage() {
  static std::string path;
  return path;
}

inline const std::string& scratch_path(const char* suffix) {
  std::string& path = scratch_storage();
  if (path.empty()) {
    const char* dir = std::getenv("SPHLUB_FUZZ_TMPDIR");
    if (!dir || !*dir) dir = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
    path = std::string(dir) + "/sphlub_fuzz_" + std::to_string(getpid()) + suffix;
    std::atexit([] { std::remove(scratch_storage().c_str()); });
  }
  return path;
}

// Writes the input to `path`; a failure here is the environment's, not a finding: stop loudly.
inline void write_scratch(const std::string& path, const std::uint8_t* data, std::size_t size) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) {
    std::perror(("fuzz: cannot write " + path).c_str());
    std::abort();
  }
  if (size > 0 && std::fwrite(data, 1, size, f) != size) {
    std::perror(("fuzz: short write to " + path).c_str());
    std::abort();
  }
  std::fclose(f);
}

// Runs `f`, swallowing the documented errors only.
template <class F>
void expect_documented_errors(F&& f) {
  try {
    f();
  } catch (const sphlub::InputError&) {
  } catch (const sphlub::SimulationError&) {
  }
}

// A broken invariant that is not an exception: print it and abort, so libFuzzer keeps the input.
[[noreturn]] inline void finding(const std::string& what) {
  std::fprintf(stderr, "==sphlub-fuzz== FINDING: %s\n", what.c_str());
  std::fflush(stderr);
  std::abort();
}

inline bool env_flag(const char* name, bool fallback) {
  const char* v = std::getenv(name);
  if (!v || !*v) return fallback;
  return std::string_view(v) != "0";
}

}  // namespace sphlub_fuzz
