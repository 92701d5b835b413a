# SPDX-License-Identifier: MIT
# A small natural-fracture run of hydraulic_fracture (R4 test 1's scenario at R_min 1.2 mm,
# ~1000 discs, pressure step 0.1 MPa) checked against its own records: summary keys and
# per-wing classes, the classes against the crack log, pressure series and joint state
# (nf_small_run.py; docs/natural_fractures.md); nf_lab --classify-only on the saved run
# reproduces its classes.
if(HFDEM_PYTHON AND HFDEM_BUILD_EXAMPLES)
  add_test(NAME "nf: a small R4 run's per-wing classes agree with its crack log, pressure series and joint state"
           COMMAND ${HFDEM_PYTHON} ${CMAKE_CURRENT_LIST_DIR}/nf_small_run.py
                   --exe $<TARGET_FILE:hydraulic_fracture> --nf-lab $<TARGET_FILE:nf_lab>
                   --work ${CMAKE_CURRENT_BINARY_DIR}/nf_small_run
                   --scenario ${PROJECT_SOURCE_DIR}/examples/scenarios/r4_test1.toml
                   -- --rmin 1.2e-3 --pressure-step 0.1e6 --no-specimen-tension --quiet)
  set_tests_properties("nf: a small R4 run's per-wing classes agree with its crack log, pressure series and joint state"
                       PROPERTIES TIMEOUT 300)
endif()

# A small R5b-like network (tests/nf/r5b_small.toml: two crossing sets of finite fractures in
# a 10 cm x 5 cm rectangle, 2573 discs at the coarse R_min 0.53 mm): summary.json's per-fracture entries against the run's
# own fractures.csv, fracture_pressure.csv, pressure_time.csv and cracks (r5b_small_run.py).
if(HFDEM_PYTHON AND HFDEM_BUILD_EXAMPLES)
  add_test(NAME "nf: a small R5b-like run reports one consistent entry per installed fracture"
           COMMAND ${HFDEM_PYTHON} ${CMAKE_CURRENT_LIST_DIR}/r5b_small_run.py
                   --exe $<TARGET_FILE:hydraulic_fracture> --work ${CMAKE_CURRENT_BINARY_DIR}/r5b_small_run
                   --scenario ${CMAKE_CURRENT_LIST_DIR}/r5b_small.toml
                   -- --pressure-step 0.1e6 --no-specimen-tension --vtk-every 0 --quiet)
  set_tests_properties("nf: a small R5b-like run reports one consistent entry per installed fracture"
                       PROPERTIES TIMEOUT 300 ENVIRONMENT "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=passive")
endif()
