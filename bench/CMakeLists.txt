# Every bench/*.cpp becomes build/bench/<name>; never registered with ctest.
find_package(benchmark REQUIRED)
file(GLOB _benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(b ${_benches})
  get_filename_component(_name ${b} NAME_WE)
  add_executable(${_name} ${b})
  target_link_libraries(${_name} PRIVATE hfdem_scenarios benchmark::benchmark)
  target_include_directories(${_name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  set_target_properties(${_name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
endforeach()

# hfdem's side of the peer comparison (bench/compare/compare.py); a plain program, not a benchmark.
add_executable(hfdem_compare ${CMAKE_CURRENT_SOURCE_DIR}/compare/hfdem_compare.cpp)
target_link_libraries(hfdem_compare PRIVATE hfdem_dev)
set_target_properties(hfdem_compare PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
