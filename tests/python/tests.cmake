# SPDX-License-Identifier: MIT
# Python-side checks of the output layer (issue 3): the .vtp/.pvd/.csv/.json files written by
# a small C++ program are read back with Python's standard library, and every plotting
# subcommand of tools/hfdem_plots.py is run headless (skipped when matplotlib is missing).
if(HFDEM_PYTHON)
  add_executable(io_vtk_sample_writer ${CMAKE_CURRENT_LIST_DIR}/vtk_sample_writer.cpp)
  find_package(nlohmann_json 3.10 REQUIRED)  # the examples' JSON files (examples/common/json_output.hpp)
  target_link_libraries(io_vtk_sample_writer PRIVATE hfdem_dev nlohmann_json::nlohmann_json)
  target_include_directories(io_vtk_sample_writer PRIVATE ${PROJECT_SOURCE_DIR}/examples/common)
  add_test(NAME "io: vtp pvd csv json read back in python"
           COMMAND ${HFDEM_PYTHON} ${CMAKE_CURRENT_LIST_DIR}/check_vtp.py $<TARGET_FILE:io_vtk_sample_writer>)
  add_test(NAME "io: hfdem_plots subcommands make PNGs of the promised size"
           COMMAND ${HFDEM_PYTHON} ${CMAKE_CURRENT_LIST_DIR}/check_plots.py
                   ${PROJECT_SOURCE_DIR}/tools/hfdem_plots.py ${CMAKE_CURRENT_LIST_DIR}/data)
  set_tests_properties("io: hfdem_plots subcommands make PNGs of the promised size"
                       PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
endif()
