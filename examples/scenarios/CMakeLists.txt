# The SPEC scenarios (include/hfdem_scenarios/: the sample tables, the hydraulic-fracture
# experiment, the calibration suite and its fit, the parameter-file fields) as a header-only
# INTERFACE target the examples, tests and benchmarks link. Application code, not library: it is
# not installed and not exported (docs/architecture.md "Scenarios").
add_library(hfdem_scenarios INTERFACE)
target_include_directories(hfdem_scenarios INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hfdem_scenarios INTERFACE hfdem_dev)
