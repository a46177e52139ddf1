// Included ahead of every source of the fuzz build (SPHLUB_FUZZ, top-level CMakeLists.txt),
// which compiles toml++ from its headers. toml++ 3.3.0 (Debian 12) has debug assertions that
// malformed TOML reaches ("[[=", "p=[}": parser.inl:3037 and :2549); the GCC release build of
// sphlub has them off (NDEBUG) and reports a normal parse error for both. The fuzz build keeps
// NDEBUG off for sphlub's own assertions, so it turns toml++'s off here, as a release build has
// them. TOML_ASSERT_ASSUME then expands to this no-op too, not to clang's __builtin_assume.
#pragma once
#define TOML_ASSERT(expr) static_cast<void>(0)
