find_package(GTest REQUIRED)
include(GoogleTest)
# One executable per test file: tests/test_<name>.cpp -> test_<name>.
file(GLOB SPHLUB_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${SPHLUB_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE sphlub::core sphlub_reference sphlub_validation
    GTest::gtest GTest::gtest_main sphlub_warnings sphlub_sanitizers)
  target_compile_definitions(${name} PRIVATE SPHLUB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SPHLUB_BINARY="$<TARGET_FILE:sphlub>")
  add_dependencies(${name} sphlub)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit TIMEOUT 1500)
endforeach()
