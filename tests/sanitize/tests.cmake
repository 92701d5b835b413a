# AddressSanitizer + UndefinedBehaviorSanitizer (issue 23 item 6): unit-test executables built
# again in a scratch build with -fsanitize=address,undefined and run there, then the fuzz replay
# of the readers (tests/fuzz, 300 mutations per seed instead of the Release ctest's 2000); any
# report fails the test (-fno-sanitize-recover). The scratch build is built without NDEBUG, so
# toml++'s internal assertions are on during the replay (docs/failure.md "Fuzzing the readers").
# Folders left out for CI time (docs/failure.md "Sanitizer ctest"): model, optimize and lab,
# flow and specimen (whole-specimen genesis and coupled runs; not measured under the sanitizers
# yet), scenarios (hydraulic-fracturing experiments and calibration suites). run_sanitized.cmake also takes ARGS_<folder> (doctest arguments,
# e.g. --test-case-exclude) and SKIP_SOURCES (test sources left out of the scratch build) for a
# subset of a folder. HFDEM_SANITIZE_TESTS=OFF skips the test.
option(HFDEM_SANITIZE_TESTS "Build and run the unit tests under ASan+UBSan as a ctest" ON)
if(HFDEM_SANITIZE_TESTS AND NOT HFDEM_INSIDE_SANITIZER_BUILD)
  add_test(NAME "sanitize: unit tests under AddressSanitizer and UndefinedBehaviorSanitizer"
    COMMAND ${CMAKE_COMMAND}
      -DHFDEM_SRC=${PROJECT_SOURCE_DIR}
      -DWORK=${CMAKE_CURRENT_BINARY_DIR}/sanitize
      "-DFOLDERS=core;contact;search;integrate;boundary;analysis;io"
      -DFUZZ_MUTATIONS=300
      -P ${CMAKE_CURRENT_SOURCE_DIR}/sanitize/run_sanitized.cmake)
  set_tests_properties("sanitize: unit tests under AddressSanitizer and UndefinedBehaviorSanitizer"
    PROPERTIES TIMEOUT 3000)
endif()
