# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.21...3.25)
project(hfdem VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Header-only DEM with pore-scale flow for hydraulic fracturing")

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

option(HFDEM_BUILD_TESTS "Build the doctest suite" ${PROJECT_IS_TOP_LEVEL})
option(HFDEM_BUILD_EXAMPLES "Build the example programs" ${PROJECT_IS_TOP_LEVEL})
option(HFDEM_BUILD_BENCH "Build the Google Benchmark programs" ${PROJECT_IS_TOP_LEVEL})

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)

add_library(hfdem INTERFACE)
add_library(hfdem::hfdem ALIAS hfdem)
target_compile_features(hfdem INTERFACE cxx_std_20)
target_include_directories(hfdem INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(hfdem INTERFACE Eigen3::Eigen Boost::headers)
target_compile_definitions(hfdem INTERFACE BOOST_ALLOW_DEPRECATED_HEADERS)

install(TARGETS hfdem EXPORT hfdemTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY tools/ DESTINATION ${CMAKE_INSTALL_DATADIR}/hfdem/tools
        FILES_MATCHING PATTERN "*.py")
install(EXPORT hfdemTargets NAMESPACE hfdem::
        DESTINATION ${CMAKE_INSTALL_DATADIR}/cmake/hfdem)
configure_package_config_file(cmake/hfdemConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/hfdemConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_DATADIR}/cmake/hfdem)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/hfdemConfigVersion.cmake
  COMPATIBILITY SameMajorVersion ARCH_INDEPENDENT)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/hfdemConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/hfdemConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_DATADIR}/cmake/hfdem)

# Settings shared by our own targets (tests, examples, benchmarks), never by the
# installed interface target.
if(HFDEM_BUILD_TESTS OR HFDEM_BUILD_EXAMPLES OR HFDEM_BUILD_BENCH)
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
  endif()
  find_package(OpenMP)
  add_library(hfdem_dev INTERFACE)
  target_link_libraries(hfdem_dev INTERFACE hfdem::hfdem)
  if(OpenMP_CXX_FOUND)
    target_link_libraries(hfdem_dev INTERFACE OpenMP::OpenMP_CXX)
  endif()
  # Warnings are errors on the project's own code (issue 23 item 6); HFDEM_WERROR=OFF for a
  # compiler newer than the one CI uses, whose new warnings should not stop a build.
  option(HFDEM_WERROR "Treat warnings as errors in the tests, examples and benchmarks" ON)
  target_compile_options(hfdem_dev INTERFACE -Wall -Wextra -Wno-unknown-pragmas
    $<$<BOOL:${HFDEM_WERROR}>:-Werror>
    $<$<CONFIG:Debug>:-fconcepts-diagnostics-depth=2>)
  find_program(HFDEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
  if(NOT HFDEM_PYTHON)
    find_program(HFDEM_PYTHON NAMES python3)
  endif()
  add_subdirectory(examples/scenarios)  # hfdem_scenarios: the SPEC scenario drivers, not installed
endif()

if(HFDEM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(HFDEM_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(HFDEM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
