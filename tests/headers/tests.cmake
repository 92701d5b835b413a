# SPDX-License-Identifier: MIT
# Every installed header is self-contained: one generated translation unit per header, which
# includes it alone and twice (the second include tests #pragma once), compiled as an OBJECT
# library against hfdem::hfdem only (no OpenMP, no example dependency), as a user's program
# would. It is part of the test build, so a header that misses an include (<span>, <cmath>)
# fails the build; the ctest entry re-runs that build step (up to date after a build: free).
# -O0: the check is about declarations, nothing is worth optimising.
file(GLOB_RECURSE _hfdem_headers CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR}/include
     ${PROJECT_SOURCE_DIR}/include/*.hpp)
set(_hfdem_header_tus)
foreach(h ${_hfdem_headers})
  string(MAKE_C_IDENTIFIER ${h} _id)
  set(_tu ${CMAKE_CURRENT_BINARY_DIR}/header_check/${_id}.cpp)
  file(CONFIGURE OUTPUT ${_tu} CONTENT "#include <${h}>\n#include <${h}>\n")
  list(APPEND _hfdem_header_tus ${_tu})
endforeach()
add_library(hfdem_header_check OBJECT ${_hfdem_header_tus})
target_link_libraries(hfdem_header_check PRIVATE hfdem::hfdem)
target_compile_options(hfdem_header_check PRIVATE -O0 -Wall -Wextra -Wno-unknown-pragmas)
add_test(NAME "headers: every installed header compiles alone and included twice"
         COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target hfdem_header_check)
# The scenario headers (examples/scenarios/include/hfdem_scenarios, not installed) are held to the
# same rule against hfdem_scenarios, so an example or test that includes one alone compiles.
file(GLOB _scenario_headers CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR}/examples/scenarios/include
     ${PROJECT_SOURCE_DIR}/examples/scenarios/include/hfdem_scenarios/*.hpp)
set(_scenario_header_tus)
foreach(h ${_scenario_headers})
  string(MAKE_C_IDENTIFIER ${h} _id)
  set(_tu ${CMAKE_CURRENT_BINARY_DIR}/header_check/${_id}.cpp)
  file(CONFIGURE OUTPUT ${_tu} CONTENT "#include <${h}>\n#include <${h}>\n")
  list(APPEND _scenario_header_tus ${_tu})
endforeach()
add_library(hfdem_scenarios_header_check OBJECT ${_scenario_header_tus})
target_link_libraries(hfdem_scenarios_header_check PRIVATE hfdem_scenarios)
target_compile_options(hfdem_scenarios_header_check PRIVATE -O0)
add_test(NAME "headers: every scenario header compiles alone and included twice"
         COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target hfdem_scenarios_header_check)
