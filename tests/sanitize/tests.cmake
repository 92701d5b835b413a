# AddressSanitizer + UndefinedBehaviorSanitizer (issue 23 item 6): the unit-test executables
# built again in a scratch build with -fsanitize=address,undefined and run there; any report
# fails the test (-fno-sanitize-recover). The calibration-heavy test_model is left out: it
# exercises the same kernels as test_flow and test_specimen at many times their cost.
# HFDEM_SANITIZE_TESTS=OFF skips it (a sanitizer build of these seven folders takes minutes).
option(HFDEM_SANITIZE_TESTS "Build and run the unit tests under ASan+UBSan as a ctest" ON)
if(HFDEM_SANITIZE_TESTS AND NOT HFDEM_INSIDE_SANITIZER_BUILD)
  add_test(NAME "sanitize: unit tests under AddressSanitizer and UndefinedBehaviorSanitizer"
    COMMAND ${CMAKE_COMMAND}
      -DHFDEM_SRC=${PROJECT_SOURCE_DIR}
      -DWORK=${CMAKE_CURRENT_BINARY_DIR}/sanitize
      "-DFOLDERS=core;contact;search;integrate;boundary;specimen;io;analysis;flow"
      -P ${CMAKE_CURRENT_SOURCE_DIR}/sanitize/run_sanitized.cmake)
  set_tests_properties("sanitize: unit tests under AddressSanitizer and UndefinedBehaviorSanitizer"
    PROPERTIES TIMEOUT 2400)
endif()
