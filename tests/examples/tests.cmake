# SPDX-License-Identifier: MIT
# Failure behaviour of the example programs (issue 23, docs/failure.md): a table of bad
# arguments per example (exit status 2, the flag named, nothing written), a locked --out
# (exit 4), a non-empty --out without --overwrite (exit 2); check_bad_arguments.py.
if(HFDEM_PYTHON AND HFDEM_BUILD_EXAMPLES)
  foreach(_ex hydraulic_fracture hf_isotropic rock_specimen calibrate calibrate_permeability flow_linear flow_radial lap_shear nf_lab compose_model)
    add_test(NAME "examples: ${_ex} refuses bad arguments (exit 2, flag named), a locked --out (exit 4), a non-empty --out (exit 2)"
             COMMAND ${HFDEM_PYTHON} ${CMAKE_CURRENT_LIST_DIR}/check_bad_arguments.py
                     --work ${CMAKE_CURRENT_BINARY_DIR}/bad_arguments_${_ex} --example ${_ex} $<TARGET_FILE:${_ex}>)
    set_tests_properties("examples: ${_ex} refuses bad arguments (exit 2, flag named), a locked --out (exit 4), a non-empty --out (exit 2)"
                         PROPERTIES TIMEOUT 300)
  endforeach()
endif()

# The page a newcomer copies (examples/compose_model): a composed model's injection into a sealed
# bonded lattice against storage alone (dP/dt = K_f Q / V) and the fluid mass balance.
if(HFDEM_PYTHON AND HFDEM_BUILD_EXAMPLES)
  add_test(NAME "examples: compose_model mean pore pressure rises at K_f Q / V within 1 %, mass balance within 5e-4"
           COMMAND ${HFDEM_PYTHON} ${CMAKE_CURRENT_LIST_DIR}/check_compose_model.py
                   --work ${CMAKE_CURRENT_BINARY_DIR}/compose_model_out $<TARGET_FILE:compose_model>)
  set_tests_properties("examples: compose_model mean pore pressure rises at K_f Q / V within 1 %, mass balance within 5e-4"
                       PROPERTIES TIMEOUT 120)
endif()
# The hydraulic-fracture scenario with one policy swapped (examples/compose_experiment: a
# flat-joint model): rigid-hole ramp K_f Q / V_w, wellbore balance, a breakdown.
if(HFDEM_PYTHON AND HFDEM_BUILD_EXAMPLES)
  add_test(NAME "examples: compose_experiment (flat-joint model) pressurises at K_f Q / V_w within 10 % explained by the hole's storage, wellbore balance 1e-6, breaks"
           COMMAND ${HFDEM_PYTHON} ${CMAKE_CURRENT_LIST_DIR}/check_compose_experiment.py
                   --work ${CMAKE_CURRENT_BINARY_DIR}/compose_experiment_out $<TARGET_FILE:compose_experiment>)
  set_tests_properties("examples: compose_experiment (flat-joint model) pressurises at K_f Q / V_w within 10 % explained by the hole's storage, wellbore balance 1e-6, breaks"
                       PROPERTIES TIMEOUT 1800)
endif()
# Divergence guards (analysis/divergence_guard.hpp): issue 23's drained-split probe blew the
# coarse mortar apart (every bond broken, wall stresses of 400 MPa) and went on; it must stop
# with exit 3 naming the guard and the flow step (check_divergence.py, ~12 s). The probe is on the
# SPEC §2 mortar row (--params spec): the fitted mortar file gives another specimen.
if(HFDEM_PYTHON AND HFDEM_BUILD_EXAMPLES)
  add_test(NAME "examples: hydraulic_fracture drained-split probe stops at a divergence guard (exit 3, guard and step named)"
           COMMAND ${HFDEM_PYTHON} ${CMAKE_CURRENT_LIST_DIR}/check_divergence.py
                   --work ${CMAKE_CURRENT_BINARY_DIR}/divergence_drained_split
                   --want "divergence guard '" --want "flow step"
                   -- $<TARGET_FILE:hydraulic_fracture> --sample mortar --resolution coarse --quiet --no-specimen-tension --params spec
                   --relaxation 1 --drained-split --volume-cap 0 --no-cavitation-void)
  set_tests_properties("examples: hydraulic_fracture drained-split probe stops at a divergence guard (exit 3, guard and step named)"
                       PROPERTIES TIMEOUT 300)
endif()
# Divergence guards of the laboratory tests (lab/guards.hpp): a calibrate UCS whose force-ratio
# limit is below what its loading reaches stops with exit 3 naming the guard, the test and the
# limit's flag (check_divergence.py --no-record, a few seconds).
if(HFDEM_PYTHON AND HFDEM_BUILD_EXAMPLES)
  add_test(NAME "examples: calibrate stops at a laboratory divergence guard (exit 3, guard and test named)"
           COMMAND ${HFDEM_PYTHON} ${CMAKE_CURRENT_LIST_DIR}/check_divergence.py --no-record
                   --work ${CMAKE_CURRENT_BINARY_DIR}/divergence_calibrate
                   --want "divergence guard 'force ratio'" --want "UCS test at loading cycle"
                   --want "divergence.force_ratio_limit 0.001"
                   -- $<TARGET_FILE:calibrate> --quiet --tests ucs --seeds 1 --size-factor 0.25 --threads 1
                   --divergence-force-ratio 0.001)
  set_tests_properties("examples: calibrate stops at a laboratory divergence guard (exit 3, guard and test named)"
                       PROPERTIES TIMEOUT 300)
endif()
