cmake_minimum_required(VERSION 3.21)
project(hfdem_consumer LANGUAGES CXX)
find_package(hfdem 0.1 REQUIRED)
add_executable(app main.cpp)
target_link_libraries(app hfdem::hfdem)
# Every installed header in one translation unit: nothing installed includes a header that is not
# (the scenario drivers of examples/scenarios stay in the source tree). Each header alone is
# compiled by the in-tree check (tests/headers/tests.cmake).
get_target_property(_inc hfdem::hfdem INTERFACE_INCLUDE_DIRECTORIES)
file(GLOB_RECURSE _headers RELATIVE ${_inc} ${_inc}/hfdem/*.hpp)
set(_all "")
foreach(h ${_headers})
  string(APPEND _all "#include <${h}>\n")
endforeach()
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/every_header.cpp "${_all}")
add_library(every_header OBJECT ${CMAKE_CURRENT_BINARY_DIR}/every_header.cpp)
target_link_libraries(every_header PRIVATE hfdem::hfdem)
