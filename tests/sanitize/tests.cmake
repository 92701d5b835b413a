# AddressSanitizer + UndefinedBehaviorSanitizer (issue 23 item 6): unit-test executables built
# again in a scratch build with -fsanitize=address,undefined and run there, then the fuzz replay
# of the readers (tests/fuzz, 300 mutations per seed instead of the Release ctest's 2000); any
# report fails the test (-fno-sanitize-recover). The scratch build is built without NDEBUG, so
# toml++'s internal assertions are on during the replay (docs/failure.md "Fuzzing the readers").
# Two ctests, so that ctest -j2 builds and runs them side by side: the small folders with the
# fuzz replay, and the flow and specimen tests in a scratch build of their own. The flow tests
# are compiled as one source (UNITY_FOLDERS, tests/CMakeLists.txt hfdem_unity_source) and run
# without their four whole-experiment studies (ARGS_flow: 53 of the folder's 60 s in Release,
# each an ensemble of full hydraulic-fracturing runs); the specimen tests (genesis, natural
# fractures) run whole. Every folder of more than one source is compiled as one (UNITY_FOLDERS);
# the lab, model, optimize and scenarios tests are a third ctest (below). run_sanitized.cmake also
# takes SKIP_SOURCES (test sources left out of the scratch build). HFDEM_SANITIZE_TESTS=OFF skips all.
# COST: ctest -j orders the tests by cost, and a fresh clone has no cost record from an earlier
# run (Testing/Temporary/CTestCostData.txt), so without it these, the longest tests, would start
# in declaration order, after the examples' and restart tests, and finish last alone. The costs
# rank the three by their measured length (lab/model/optimize/scenarios about 720 s, flow and
# specimen about 390 s, the small folders about 345 s, fresh-clone CI at load 2), so ctest -j2
# starts the two longest together and the third when the shorter of them ends.
option(HFDEM_SANITIZE_TESTS "Build and run the unit tests under ASan+UBSan as a ctest" ON)
if(HFDEM_SANITIZE_TESTS AND NOT HFDEM_INSIDE_SANITIZER_BUILD)
  add_test(NAME "sanitize: unit tests under AddressSanitizer and UndefinedBehaviorSanitizer"
    COMMAND ${CMAKE_COMMAND}
      -DHFDEM_SRC=${PROJECT_SOURCE_DIR}
      -DWORK=${CMAKE_CURRENT_BINARY_DIR}/sanitize
      "-DFOLDERS=core;contact;search;integrate;boundary;analysis;io"
      "-DUNITY_FOLDERS=contact;search;integrate;boundary;analysis;io"
      -DFUZZ_MUTATIONS=300
      -P ${CMAKE_CURRENT_SOURCE_DIR}/sanitize/run_sanitized.cmake)
  set_tests_properties("sanitize: unit tests under AddressSanitizer and UndefinedBehaviorSanitizer"
    PROPERTIES TIMEOUT 3000 COST 10000)
  add_test(NAME "sanitize: flow and specimen unit tests under AddressSanitizer and UndefinedBehaviorSanitizer"
    COMMAND ${CMAKE_COMMAND}
      -DHFDEM_SRC=${PROJECT_SOURCE_DIR}
      -DWORK=${CMAKE_CURRENT_BINARY_DIR}/sanitize_flow
      "-DFOLDERS=specimen;flow"
      "-DUNITY_FOLDERS=specimen;flow"
      "-DARGS_flow=--test-case-exclude=unstressed*,Kirsch*,*follows sigma_H within*,*doubling the mechanical sub-steps*"
      -P ${CMAKE_CURRENT_SOURCE_DIR}/sanitize/run_sanitized.cmake)
  set_tests_properties("sanitize: flow and specimen unit tests under AddressSanitizer and UndefinedBehaviorSanitizer"
    PROPERTIES TIMEOUT 3000 COST 20000)
endif()
# The lab, model, optimize and scenarios tests (issue 23 item 6), each folder compiled as one
# source, in a scratch build of their own (a third ctest, side by side with the two above under
# ctest -j2), without their heaviest cases (docs/failure.md "Sanitizer ctest"): lab without the
# multi-seed lap-shear fits, the lap-shear stiffness, the 3-seed Brazilian reproducibility, the
# UCS regression record, the flat-joint packing and the margins of a small calibration run (its
# recorded values are of the Release build; the rigs run in the cases kept); scenarios without the
# whole-experiment studies (ARGS_scenarios). Every source of the four folders is compiled.
if(HFDEM_SANITIZE_TESTS AND NOT HFDEM_INSIDE_SANITIZER_BUILD)
  add_test(NAME "sanitize: lab, model, optimize and scenarios unit tests under AddressSanitizer and UndefinedBehaviorSanitizer"
    COMMAND ${CMAKE_COMMAND}
      -DHFDEM_SRC=${PROJECT_SOURCE_DIR}
      -DWORK=${CMAKE_CURRENT_BINARY_DIR}/sanitize_lab
      "-DFOLDERS=lab;model;optimize;scenarios"
      "-DUNITY_FOLDERS=lab;model;scenarios"
      "-DARGS_lab=--test-case-exclude=lap shear: the fitted*,lap shear: the elastic stiffness*,rigs: Brazilian disc with platen friction*,rigs: small mortar UCS*,flat-joint specimen*,lab guards: a small calibration run*"
      "-DARGS_scenarios=--test-case-exclude=unstressed*,Kirsch*,*follows sigma_H within*,*doubling the mechanical sub-steps*,*halving the platen rate*,*a real tiny fit*"
      -P ${CMAKE_CURRENT_SOURCE_DIR}/sanitize/run_sanitized.cmake)
  set_tests_properties("sanitize: lab, model, optimize and scenarios unit tests under AddressSanitizer and UndefinedBehaviorSanitizer"
    PROPERTIES TIMEOUT 3000 COST 30000)
endif()
