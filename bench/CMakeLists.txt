file(GLOB SPHLUB_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${SPHLUB_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE sphlub::core sphlub_reference benchmark::benchmark
    sphlub_warnings)
  # Smoke run so the benchmarks keep working (speed is never asserted).
  add_test(NAME smoke_${name} COMMAND ${name} --benchmark_min_time=0.01 --benchmark_filter=/1000/)
  set_tests_properties(smoke_${name} PROPERTIES LABELS bench_smoke)
endforeach()
