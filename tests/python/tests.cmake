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

# Real-client check of the VTK series (issue 23): rock_specimen and a coarse hydraulic_fracture
# run with --out relative, absolute and with "..", every .pvd entry resolved from the .pvd's
# folder and read with VTK's vtkXMLPolyDataReader (Debian python3-vtk9; skipped, status 77,
# when it is missing).
if(HFDEM_PYTHON AND HFDEM_BUILD_EXAMPLES)
  execute_process(COMMAND ${HFDEM_PYTHON} -c "import vtkmodules.vtkIOXML"
                  RESULT_VARIABLE _hfdem_no_vtk OUTPUT_QUIET ERROR_QUIET)
  if(_hfdem_no_vtk)
    message(STATUS "hfdem: python3-vtk9 not found: the 'io: ... vtkXMLPolyDataReader' tests will be skipped")
  endif()
  add_test(NAME "io: rock_specimen .pvd entries resolve and open in vtkXMLPolyDataReader for any --out"
           COMMAND ${HFDEM_PYTHON} ${CMAKE_CURRENT_LIST_DIR}/check_vtk_client.py
                   --work ${CMAKE_CURRENT_BINARY_DIR}/vtk_client_rock_specimen
                   -- $<TARGET_FILE:rock_specimen> --material mortar --rmin 2e-3 --quiet)
  add_test(NAME "io: hydraulic_fracture .pvd entries resolve and open in vtkXMLPolyDataReader for any --out"
           COMMAND ${HFDEM_PYTHON} ${CMAKE_CURRENT_LIST_DIR}/check_vtk_client.py
                   --work ${CMAKE_CURRENT_BINARY_DIR}/vtk_client_hydraulic_fracture
                   -- $<TARGET_FILE:hydraulic_fracture> --sample mortar --rmin 1.3e-3 --pressure-step 0.5e6
                      --vtk-every 5 --max-post-reach-fraction 0.5 --quiet)
  # a natural-fracture scenario adds vtk/natural_fractures.pvd (the joints' state per snapshot)
  add_test(NAME "io: hydraulic_fracture natural-fracture .pvd series resolve and open in vtkXMLPolyDataReader for any --out"
           COMMAND ${HFDEM_PYTHON} ${CMAKE_CURRENT_LIST_DIR}/check_vtk_client.py
                   --work ${CMAKE_CURRENT_BINARY_DIR}/vtk_client_hydraulic_fracture_nf
                   -- $<TARGET_FILE:hydraulic_fracture> --scenario ${PROJECT_SOURCE_DIR}/examples/scenarios/r4_test1.toml
                      --rmin 1.2e-3 --pressure-step 0.5e6 --no-specimen-tension --vtk-every 5
                      --max-post-reach-fraction 0.5 --quiet)
  set_tests_properties("io: rock_specimen .pvd entries resolve and open in vtkXMLPolyDataReader for any --out"
                       "io: hydraulic_fracture .pvd entries resolve and open in vtkXMLPolyDataReader for any --out"
                       "io: hydraulic_fracture natural-fracture .pvd series resolve and open in vtkXMLPolyDataReader for any --out"
                       PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()
