# libFuzzer targets (SPHLUB_FUZZ=ON, clang): the readers of everything a user hands sphlub.
#   fuzz_scene        parse_scene(text, name, dir, overrides): TOML text + `--set` strings
#   fuzz_sphere_csv   read_sphere_csv(path)
#   fuzz_lammps_data  read_lammps_data(path)
#   fuzz_checkpoint   restart_run(path) (HDF5, either mode)
# The library they link is instrumented by the top-level SPHLUB_FUZZ block (coverage, ASan,
# UBSan). Seeds are in corpus/<target>/, dictionaries in <target>.dict. Each target is also a
# ctest test (label `fuzz`) that fuzzes for SPHLUB_FUZZ_SECONDS and fails on any finding; new
# inputs go to the build tree (fuzz/work/<target>/corpus), never into the committed seeds.
# scripts/fuzz.sh configures, builds and runs all of this in build-fuzz/.
# Leaks allocated inside Debian's HDF5 (its own error paths on corrupt files) are suppressed by
# lsan.supp; crashes and hangs inside HDF5 on corrupt files are not, and are findings: at the
# time of writing fuzz_checkpoint fails within seconds on them (issue 18's fuzzing report).
set(SPHLUB_FUZZ_SECONDS 30 CACHE STRING "seconds each fuzz target runs as a ctest test")
set(SPHLUB_FUZZ_TARGETS scene sphere_csv lammps_data checkpoint)
find_program(SPHLUB_LLVM_SYMBOLIZER NAMES llvm-symbolizer llvm-symbolizer-14)

foreach(t IN LISTS SPHLUB_FUZZ_TARGETS)
  add_executable(fuzz_${t} fuzz_${t}.cpp)
  target_include_directories(fuzz_${t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(fuzz_${t} PRIVATE sphlub::core sphlub_warnings sphlub_sanitizers)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  set_target_properties(fuzz_${t} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

  set(work ${CMAKE_CURRENT_BINARY_DIR}/work/${t})
  file(MAKE_DIRECTORY ${work}/corpus ${work}/artifacts)
  set(args -max_total_time=${SPHLUB_FUZZ_SECONDS} -timeout=10 -rss_limit_mb=2048
    -print_final_stats=1 -artifact_prefix=${work}/artifacts/)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${t}.dict)
    list(APPEND args -dict=${CMAKE_CURRENT_SOURCE_DIR}/${t}.dict)
  endif()
  add_test(NAME fuzz_${t} COMMAND fuzz_${t} ${args} ${work}/corpus
    ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t})
  math(EXPR limit "${SPHLUB_FUZZ_SECONDS} + 120")
  set(env "UBSAN_OPTIONS=print_stacktrace=1"
    "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
  if(SPHLUB_LLVM_SYMBOLIZER)
    list(APPEND env "ASAN_SYMBOLIZER_PATH=${SPHLUB_LLVM_SYMBOLIZER}")
  endif()
  set_tests_properties(fuzz_${t} PROPERTIES LABELS fuzz TIMEOUT ${limit}
    WORKING_DIRECTORY ${work} ENVIRONMENT "${env}")
endforeach()
target_link_libraries(fuzz_checkpoint PRIVATE HDF5::HDF5)
