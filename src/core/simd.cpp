#include "core/simd.hpp"

#include <cstdlib>

namespace sphlub::simd {

namespace {
int pick_width() {
  const char* env = std::getenv("SPHLUB_FLUID_SIMD");
  const int want = env != nullptr ? std::atoi(env) : 8;
#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
  __builtin_cpu_init();
  const bool avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  const bool avx512 = avx2 && __builtin_cpu_supports("avx512f") &&
                      __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512vl") &&
                      __builtin_cpu_supports("popcnt");
  if (want == 0 || want == 2 || !avx2) return 2;
  if (want == 4 || !avx512) return 4;
  return 8;
#else
  (void)want;
  return 2;
#endif
}
}  // namespace

int width() {
  static const int w = pick_width();
  return w;
}

}  // namespace sphlub::simd
