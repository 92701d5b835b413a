# SPDX-License-Identifier: MIT
# Kill-and-restart of the examples from the command line (issue 3 item 5): each example runs
# uninterrupted, then with --checkpoint-every and a deterministic stop (as if killed), then
# with --restart; every output file must equal the uninterrupted run's (JSON: but the
# wall_time* keys), and damaged checkpoints or other options must be refused
# (kill_and_restart.py). A run killed by real SIGKILLs at random moments and restarted each
# time must end with the same outputs (sigkill_restart.py), and so must a run on 2 threads
# against one on 1 thread (thread_determinism.py). The examples are targets of
# examples/CMakeLists.txt.
if(HFDEM_PYTHON AND HFDEM_BUILD_EXAMPLES)
  add_test(NAME "restart: hydraulic_fracture mortar coarse stopped and restarted equals the uninterrupted run"
           COMMAND ${HFDEM_PYTHON} ${CMAKE_CURRENT_LIST_DIR}/kill_and_restart.py
                   --exe $<TARGET_FILE:hydraulic_fracture> --work ${CMAKE_CURRENT_BINARY_DIR}/restart_hydraulic_fracture
                   --every 120 --stop-option=--stop-after-steps --stop 300 --changed-option=--mech-steps=21
                   --changed-name mech_steps --other-run-option=--seed=2
                   -- --sample mortar --resolution coarse --pressure-step 0.1e6 --quiet)
  # a natural-fracture run (R4 test 1's scenario, ~1000 discs): joints, formed joints, fracture
  # apertures and the slip baseline of the classifier go through the checkpoint
  add_test(NAME "restart: hydraulic_fracture R4 natural-fracture scenario stopped and restarted equals the uninterrupted run"
           COMMAND ${HFDEM_PYTHON} ${CMAKE_CURRENT_LIST_DIR}/kill_and_restart.py
                   --exe $<TARGET_FILE:hydraulic_fracture> --work ${CMAKE_CURRENT_BINARY_DIR}/restart_hydraulic_fracture_nf
                   --every 150 --stop-option=--stop-after-steps --stop 500 --changed-option=--mech-steps=21
                   -- --scenario ${PROJECT_SOURCE_DIR}/examples/scenarios/r4_test1.toml --rmin 1.2e-3
                      --pressure-step 0.1e6 --no-specimen-tension --quiet)
  add_test(NAME "restart: calibrate ucs one seed stopped and restarted equals the uninterrupted run"
           COMMAND ${HFDEM_PYTHON} ${CMAKE_CURRENT_LIST_DIR}/kill_and_restart.py
                   --exe $<TARGET_FILE:calibrate> --work ${CMAKE_CURRENT_BINARY_DIR}/restart_calibrate
                   --every 10000 --stop-option=--stop-after-cycles --stop 25000 --changed-option=--rate=2e-7
                   --changed-name rate --other-run-option=--max-rate-factor=2
                   -- --material mortar --tests ucs --seeds 1 --size-factor 0.25 --threads 1 --quiet)
  add_test(NAME "restart: hydraulic_fracture mortar coarse killed by SIGKILL three times and restarted equals the uninterrupted run"
           COMMAND ${HFDEM_PYTHON} ${CMAKE_CURRENT_LIST_DIR}/sigkill_restart.py
                   --exe $<TARGET_FILE:hydraulic_fracture> --work ${CMAKE_CURRENT_BINARY_DIR}/sigkill_hydraulic_fracture
                   --every 40 --kills 3 --seed 7
                   -- --sample mortar --resolution coarse --pressure-step 0.1e6 --quiet)
  # the recorded guard margins are those of the SPEC §2 mortar row (--params spec), not of the fitted file
  add_test(NAME "restart: hydraulic_fracture mortar coarse on 1 and 2 threads writes identical outputs"
           COMMAND ${HFDEM_PYTHON} ${CMAKE_CURRENT_LIST_DIR}/thread_determinism.py
                   --exe $<TARGET_FILE:hydraulic_fracture> --work ${CMAKE_CURRENT_BINARY_DIR}/threads_hydraulic_fracture
                   --margin=pressure_over_P_ref=0.8205:0.05 --margin=pressure_rise_over_P_ref=0.0072:0.005
                   --margin=wall_stress_offset_over_P_ref=0.0038:0.003 --margin=bonds_broken_in_a_step_fraction=0.0004:0.0008
                   --margin=force_ratio=0.0095:0.002 --margin=ledger_error_over_injected=5e-12:1e-9
                   -- --sample mortar --resolution coarse --pressure-step 0.1e6 --params spec --quiet)
  # the flow examples: a restart with another option is refused naming it, one into another
  # run's folder by the folder's run key (that folder untouched), one into its own folder ends
  # with the same summary (refuse_other_run.py)
  add_test(NAME "restart: flow_radial checkpoint of other options or into another run's folder is refused, into its own continues"
           COMMAND ${HFDEM_PYTHON} ${CMAKE_CURRENT_LIST_DIR}/refuse_other_run.py
                   --exe $<TARGET_FILE:flow_radial> --work ${CMAKE_CURRENT_BINARY_DIR}/refuse_flow_radial
                   --every 50 --changed-option=--cut=0.5 --changed-name cut --other-run-option=--no-plug
                   -- --quiet)
  add_test(NAME "restart: flow_linear checkpoint of other options or into another run's folder is refused, into its own continues"
           COMMAND ${HFDEM_PYTHON} ${CMAKE_CURRENT_LIST_DIR}/refuse_other_run.py
                   --exe $<TARGET_FILE:flow_linear> --work ${CMAKE_CURRENT_BINARY_DIR}/refuse_flow_linear
                   --every 50 --changed-option=--scheme=explicit --changed-name scheme --other-run-option=--scheme=explicit
                   -- --quiet)
  set_tests_properties("restart: hydraulic_fracture mortar coarse stopped and restarted equals the uninterrupted run"
                       "restart: hydraulic_fracture mortar coarse killed by SIGKILL three times and restarted equals the uninterrupted run"
                       "restart: hydraulic_fracture mortar coarse on 1 and 2 threads writes identical outputs"
                       "restart: calibrate ucs one seed stopped and restarted equals the uninterrupted run"
                       "restart: hydraulic_fracture R4 natural-fracture scenario stopped and restarted equals the uninterrupted run"
                       PROPERTIES TIMEOUT 600)
  # two OpenMP threads beside another test would oversubscribe the two cores
  set_tests_properties("restart: hydraulic_fracture mortar coarse on 1 and 2 threads writes identical outputs"
                       PROPERTIES RUN_SERIAL TRUE)
endif()
