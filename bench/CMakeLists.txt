file(GLOB SPHLUB_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${SPHLUB_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  # The side-by-side comparison links LAMMPS; without it that program is skipped.
  if(name STREQUAL "bench_vs_lammps" AND NOT LAMMPS_FOUND)
    message(STATUS "sphlub: LAMMPS not found, ${name} skipped")
    continue()
  endif()
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE sphlub::core sphlub_reference benchmark::benchmark
    sphlub_warnings)
  if(name STREQUAL "bench_vs_lammps")
    target_link_libraries(${name} PRIVATE LAMMPS::lammps)
  endif()
  if(OpenMP_CXX_FOUND)
    target_link_libraries(${name} PRIVATE OpenMP::OpenMP_CXX)  # the SPH benchmarks set threads
  endif()
  if(name STREQUAL "bench_production")
    # the sheared states of bench/make_states.sh (not committed; `make bench_states`); the smoke
    # test below makes tiny ones
    target_compile_definitions(${name} PRIVATE
      SPHLUB_BENCH_STATES_DEFAULT="${CMAKE_BINARY_DIR}/bench_states")
    add_test(NAME bench_states_tiny COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/make_states.sh --tiny
      ${CMAKE_BINARY_DIR}/bench_states_tiny $<TARGET_FILE:sphlub>)
    set_tests_properties(bench_states_tiny PROPERTIES FIXTURES_SETUP bench_states_tiny
      LABELS bench_smoke)
    add_test(NAME smoke_${name} COMMAND ${name} --benchmark_min_time=0.01
      --benchmark_filter=LubricationDynamics/phi04_L16|Suspension/phi04_L8)
    set_tests_properties(smoke_${name} PROPERTIES LABELS bench_smoke
      FIXTURES_REQUIRED bench_states_tiny
      ENVIRONMENT SPHLUB_BENCH_STATES=${CMAKE_BINARY_DIR}/bench_states_tiny)
    continue()
  endif()
  # Smoke run so the benchmarks keep working (speed is never asserted).
  set(smoke_filter /1000/)
  if(name STREQUAL "bench_suspension")
    set(smoke_filter BM_SuspensionStep/8/)
  endif()
  add_test(NAME smoke_${name} COMMAND ${name} --benchmark_min_time=0.01
    --benchmark_filter=${smoke_filter})
  set_tests_properties(smoke_${name} PROPERTIES LABELS bench_smoke)
endforeach()

# The production states for bench_production (bench/make_states.sh; minutes): make bench_states
add_custom_target(bench_states
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/make_states.sh ${CMAKE_BINARY_DIR}/bench_states
    $<TARGET_FILE:sphlub>
  DEPENDS sphlub USES_TERMINAL)
