# SPDX-License-Identifier: MIT
# Fuzzing of the input readers (issue 23 item 6; readers.hpp): a deterministic replay of the
# committed corpus (tests/fuzz/corpus) and 2000 mutations of each seed, built with the normal
# compiler so CI runs it without clang; with clang, libFuzzer targets (not run by ctest):
#   CXX=clang++ cmake -S . -B build-fuzz -DHFDEM_FUZZ=ON && cmake --build build-fuzz --target fuzz_toml fuzz_checkpoint fuzz_table
#   build-fuzz/tests/fuzz_toml -max_total_time=3600 tests/fuzz/corpus/toml
find_package(tomlplusplus REQUIRED)
get_target_property(_fuzz_tomlpp tomlplusplus::tomlplusplus INTERFACE_INCLUDE_DIRECTORIES)
add_executable(fuzz_replay ${CMAKE_CURRENT_LIST_DIR}/replay.cpp)
target_link_libraries(fuzz_replay PRIVATE hfdem_scenarios)  # the readers include the scenarios' parameter_file.hpp
target_include_directories(fuzz_replay SYSTEM PRIVATE ${_fuzz_tomlpp})
target_include_directories(fuzz_replay PRIVATE ${PROJECT_SOURCE_DIR}/examples/common ${PROJECT_SOURCE_DIR}/examples)
add_test(NAME "fuzz: corpus and 2000 mutations per seed through the TOML, checkpoint and run-table readers (accepted or refused by name)"
         COMMAND fuzz_replay ${CMAKE_CURRENT_LIST_DIR}/corpus ${CMAKE_CURRENT_BINARY_DIR}/fuzz_scratch 2000)
option(HFDEM_FUZZ "libFuzzer targets of the readers (clang only)" OFF)
if(HFDEM_FUZZ AND CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  foreach(_r toml checkpoint table)
    add_executable(fuzz_${_r} ${CMAKE_CURRENT_LIST_DIR}/fuzz_target.cpp)
    target_link_libraries(fuzz_${_r} PRIVATE hfdem_scenarios)
    target_include_directories(fuzz_${_r} SYSTEM PRIVATE ${_fuzz_tomlpp})
    target_include_directories(fuzz_${_r} PRIVATE ${PROJECT_SOURCE_DIR}/examples/common ${PROJECT_SOURCE_DIR}/examples)
    target_compile_options(fuzz_${_r} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(fuzz_${_r} PRIVATE -fsanitize=fuzzer,address,undefined)
  endforeach()
  target_compile_definitions(fuzz_toml PRIVATE HFDEM_FUZZ_READER=0)
  target_compile_definitions(fuzz_checkpoint PRIVATE HFDEM_FUZZ_READER=1)
  target_compile_definitions(fuzz_table PRIVATE HFDEM_FUZZ_READER=2)
endif()
