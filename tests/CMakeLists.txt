# One doctest main, compiled once; one test executable per library folder,
# built from every tests/<folder>/*.cpp (drop a file in, it is built).
find_package(doctest REQUIRED)
include(doctest)

add_library(hfdem_test_main OBJECT main.cpp)
target_link_libraries(hfdem_test_main PUBLIC hfdem_dev doctest::doctest)
target_include_directories(hfdem_test_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

# One precompiled header, built once by a tiny target and reused by every test executable
# (STYLE C7.3). The doctest main above must not see it (it defines the implementation).
add_library(hfdem_test_pch OBJECT pch.cpp)
target_link_libraries(hfdem_test_pch PRIVATE hfdem_dev doctest::doctest)
target_precompile_headers(hfdem_test_pch PRIVATE
  <doctest/doctest.h> <Eigen/Core> <vector> <cmath> <span> <algorithm>)
target_compile_definitions(hfdem_test_pch PRIVATE
  HFDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" HFDEM_PYTHON="${HFDEM_PYTHON}")

# ctest -j2 runs two tests at once on the 2-core CI machine. Two OpenMP threads per test would
# oversubscribe the cores, and libgomp's spin-waiting then made a coupled run up to 20x slower
# (docs/performance.md). Tests that compare thread counts set them explicitly.
set(HFDEM_TEST_ENVIRONMENT "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=passive")

foreach(folder core contact search integrate flow boundary specimen model io analysis optimize lab scenarios)
  file(GLOB _srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  if(HFDEM_INSIDE_SANITIZER_BUILD)  # sources the sanitizer ctest leaves out (tests/sanitize/tests.cmake)
    foreach(_skip ${HFDEM_SANITIZE_SKIP_SOURCES})
      list(FILTER _srcs EXCLUDE REGEX "/${_skip}$")
    endforeach()
  endif()
  if(_srcs)
    add_executable(test_${folder} ${_srcs})
    target_link_libraries(test_${folder} PRIVATE hfdem_test_main)
    target_precompile_headers(test_${folder} REUSE_FROM hfdem_test_pch)
    target_compile_definitions(test_${folder} PRIVATE
      HFDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" HFDEM_PYTHON="${HFDEM_PYTHON}")
    doctest_discover_tests(test_${folder} TEST_PREFIX "${folder}: "
      WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
      PROPERTIES ENVIRONMENT "${HFDEM_TEST_ENVIRONMENT}")
  endif()
endforeach()

# The scenario drivers (examples/scenarios, hfdem_scenarios) are tested in tests/scenarios, with
# the examples' parameter files (examples/common/parameter_toml.hpp, toml++); the examples' JSON
# files (json_output.hpp, nlohmann-json) with io.
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
get_target_property(_tomlpp_include tomlplusplus::tomlplusplus INTERFACE_INCLUDE_DIRECTORIES)
target_link_libraries(test_scenarios PRIVATE hfdem_scenarios)
target_include_directories(test_scenarios SYSTEM PRIVATE ${_tomlpp_include})  # header-only, as the examples
target_include_directories(test_scenarios PRIVATE ${PROJECT_SOURCE_DIR}/examples/common)
target_link_libraries(test_io PRIVATE nlohmann_json::nlohmann_json)
target_include_directories(test_io PRIVATE ${PROJECT_SOURCE_DIR}/examples/common)

# Extra registrations (python checks, package consumer) live in their own files.
file(GLOB _extra CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/tests.cmake)
foreach(f ${_extra})
  include(${f})
endforeach()
get_property(_registered DIRECTORY PROPERTY TESTS)
if(_registered)
  set_tests_properties(${_registered} PROPERTIES ENVIRONMENT "${HFDEM_TEST_ENVIRONMENT}")
endif()
