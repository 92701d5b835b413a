# AddressSanitizer + UndefinedBehaviorSanitizer (issue 23 item 6): unit-test executables built
# again in a scratch build with -fsanitize=address,undefined and run there; any report fails the
# test (-fno-sanitize-recover). The six folders below keep the scratch build to a few minutes of
# CPU; test_model, test_flow, test_specimen and test_io (larger, mostly the same kernels) are left
# out for CI time. HFDEM_SANITIZE_TESTS=OFF skips the test.
option(HFDEM_SANITIZE_TESTS "Build and run the unit tests under ASan+UBSan as a ctest" ON)
if(HFDEM_SANITIZE_TESTS AND NOT HFDEM_INSIDE_SANITIZER_BUILD)
  add_test(NAME "sanitize: unit tests under AddressSanitizer and UndefinedBehaviorSanitizer"
    COMMAND ${CMAKE_COMMAND}
      -DHFDEM_SRC=${PROJECT_SOURCE_DIR}
      -DWORK=${CMAKE_CURRENT_BINARY_DIR}/sanitize
      "-DFOLDERS=core;contact;search;integrate;boundary;analysis"
      -P ${CMAKE_CURRENT_SOURCE_DIR}/sanitize/run_sanitized.cmake)
  set_tests_properties("sanitize: unit tests under AddressSanitizer and UndefinedBehaviorSanitizer"
    PROPERTIES TIMEOUT 3000)
endif()
