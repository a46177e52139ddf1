find_package(GTest REQUIRED)
include(GoogleTest)
# One executable per test file: tests/test_<name>.cpp -> test_<name>. Files named
# test_crosscheck_<code>.cpp hold sphlub to reference data made by another code: label
# `crosscheck`, run against data/reference/ (stored) and, when that code is installed, against a
# set regenerated with a fresh seed in the build tree (live).
file(GLOB SPHLUB_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${SPHLUB_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE sphlub::core sphlub_reference sphlub_validation
    GTest::gtest GTest::gtest_main sphlub_warnings sphlub_sanitizers)
  target_compile_definitions(${name} PRIVATE SPHLUB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SPHLUB_BINARY="$<TARGET_FILE:sphlub>")
  add_dependencies(${name} sphlub)
  if(name MATCHES "^test_crosscheck_(.*)$")
    set(code ${CMAKE_MATCH_1})
    # Stored reference files.
    add_test(NAME crosscheck_stored_${code} COMMAND ${name})
    set_tests_properties(crosscheck_stored_${code} PROPERTIES LABELS crosscheck TIMEOUT 600
      ENVIRONMENT "SPHLUB_CROSSCHECK_DIR=${PROJECT_SOURCE_DIR}/data/reference")
    # Live: regenerate a small set with a fresh seed, then compare the same way.
    if(TARGET sphlub_ref_${code})
      set(live_dir ${CMAKE_BINARY_DIR}/crosscheck_live/${code})
      add_test(NAME crosscheck_live_${code}_generate
        COMMAND ${CMAKE_COMMAND} -E env LD_LIBRARY_PATH=/usr/lib/x86_64-linux-gnu/openmm
                $<TARGET_FILE:sphlub_ref_${code}> --live --seed random --out-dir ${live_dir})
      set_tests_properties(crosscheck_live_${code}_generate PROPERTIES LABELS crosscheck
        TIMEOUT 900 FIXTURES_SETUP live_${code})
      add_test(NAME crosscheck_live_${code} COMMAND ${name})
      set_tests_properties(crosscheck_live_${code} PROPERTIES LABELS crosscheck TIMEOUT 600
        ENVIRONMENT "SPHLUB_CROSSCHECK_DIR=${live_dir}" FIXTURES_REQUIRED live_${code})
    endif()
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit TIMEOUT 1500)
  endif()
endforeach()

# The user-facing LAMMPS cross-check of README ("Cross-checking a configuration with LAMMPS"),
# run end to end when LAMMPS's `lmp` is installed.
find_program(SPHLUB_LMP lmp)
if(SPHLUB_LMP)
  add_test(NAME crosscheck_example_lammps
    COMMAND bash ${PROJECT_SOURCE_DIR}/data/examples/lammps_crosscheck/run_example.sh
            $<TARGET_FILE:sphlub> ${CMAKE_BINARY_DIR}/crosscheck_example)
  set_tests_properties(crosscheck_example_lammps PROPERTIES LABELS crosscheck TIMEOUT 300)
endif()
