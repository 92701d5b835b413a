# Build-must-fail checks: the target is excluded from `all`; the test builds it and expects
# the readable slot message in the compiler output.
add_executable(bad_search_slot_ko EXCLUDE_FROM_ALL ${CMAKE_CURRENT_SOURCE_DIR}/compile_fail/bad_search_slot.cpp)
target_link_libraries(bad_search_slot_ko PRIVATE hfdem_dev)
add_test(NAME "compile_fail: a bad search slot is named in the diagnostic"
  COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target bad_search_slot_ko)
set_tests_properties("compile_fail: a bad search slot is named in the diagnostic" PROPERTIES
  PASS_REGULAR_EXPRESSION "model::search must satisfy search::NeighborSearch")
add_executable(unnamed_policy_checkpoint_ko EXCLUDE_FROM_ALL ${CMAKE_CURRENT_SOURCE_DIR}/compile_fail/unnamed_policy_checkpoint.cpp)
target_link_libraries(unnamed_policy_checkpoint_ko PRIVATE hfdem_dev)
add_test(NAME "compile_fail: checkpointing a model with an unnamed policy names the slot"
  COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target unnamed_policy_checkpoint_ko)
set_tests_properties("compile_fail: checkpointing a model with an unnamed policy names the slot" PROPERTIES
  PASS_REGULAR_EXPRESSION "model::damping needs `static constexpr std::string_view name\\(\\)`")
