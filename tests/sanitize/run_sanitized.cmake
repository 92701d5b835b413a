# Configure the project's tests in ${WORK} with ASan+UBSan, build test_<folder> for each of
# ${FOLDERS} (and fuzz_replay) with ${JOBS} jobs, run each test executable (doctest arguments
# ${ARGS_<folder>}: test cases left out for time) and the fuzz replay (${FUZZ_MUTATIONS}
# mutations per seed); a sanitizer report aborts the executable (-fno-sanitize-recover=all),
# which fails this script. ${SKIP_SOURCES}: test sources left out of the scratch build (time);
# ${UNITY_FOLDERS}: folders compiled as one source each (tests/CMakeLists.txt hfdem_unity_source).
# Leak checking is off: LeakSanitizer needs ptrace, which sandboxes and containers often
# forbid; the address and UB checks do not. Prints the time of the build and of each run.
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    string(LENGTH "${out}" n)
    if(n GREATER 8000)
      math(EXPR from "${n} - 8000")
      string(SUBSTRING "${out}" ${from} 8000 out)
    endif()
    message(FATAL_ERROR "command failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
endfunction()
if(NOT JOBS)
  set(JOBS 2)
endif()
# GCC's flow-based warnings see the sanitizers' instrumentation, and GCC 12 -O1 with it reports
# `maybe-uninitialized` on the copy of a std::optional<Eigen::Vector2d> that is engaged only when
# set (flow::coupling_params::wellbore_point, copied in lab/permeameter.hpp): warnings, not errors,
# here; the Release build keeps -Werror on all of them.
set(flags "-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -O1 -g -Wno-error=maybe-uninitialized -Wno-error=array-bounds -Wno-error=stringop-overflow")
string(TIMESTAMP t0 "%s")
# The two lists reach the scratch configure through a cache script (-C): passed as -D arguments
# through run()'s ARGN they would be split at their semicolons, and only the first folder kept.
file(MAKE_DIRECTORY ${WORK})
file(WRITE ${WORK}/sanitize.init.cmake
     "set(HFDEM_SANITIZE_SKIP_SOURCES \"${SKIP_SOURCES}\" CACHE STRING \"\" FORCE)\n"
     "set(HFDEM_SANITIZE_UNITY_FOLDERS \"${UNITY_FOLDERS}\" CACHE STRING \"\" FORCE)\n")
run(${CMAKE_COMMAND} -C ${WORK}/sanitize.init.cmake -S ${HFDEM_SRC} -B ${WORK} -DCMAKE_BUILD_TYPE=None
    "-DCMAKE_CXX_FLAGS=${flags}" -DHFDEM_BUILD_EXAMPLES=OFF -DHFDEM_BUILD_BENCH=OFF
    -DHFDEM_INSIDE_SANITIZER_BUILD=ON)
set(targets)
foreach(f ${FOLDERS})
  list(APPEND targets test_${f})
endforeach()
if(FUZZ_MUTATIONS)
  list(APPEND targets fuzz_replay)
endif()
run(${CMAKE_COMMAND} --build ${WORK} -j${JOBS} --target ${targets})
string(TIMESTAMP t1 "%s")
math(EXPR dt "${t1} - ${t0}")
message(STATUS "sanitizer build of ${targets}: ${dt} s")
set(ENV{ASAN_OPTIONS} "detect_leaks=0:abort_on_error=0:halt_on_error=1")
set(ENV{UBSAN_OPTIONS} "print_stacktrace=1:halt_on_error=1")
set(ENV{OMP_NUM_THREADS} "1")
set(ENV{OMP_WAIT_POLICY} "passive")
foreach(f ${FOLDERS})
  string(TIMESTAMP a "%s")
  run(${WORK}/tests/test_${f} ${ARGS_${f}})
  string(TIMESTAMP b "%s")
  math(EXPR dt "${b} - ${a}")
  message(STATUS "test_${f} ${ARGS_${f}} under ASan+UBSan: clean, ${dt} s")
endforeach()
if(FUZZ_MUTATIONS)
  string(TIMESTAMP a "%s")
  run(${WORK}/tests/fuzz_replay ${HFDEM_SRC}/tests/fuzz/corpus ${WORK}/fuzz_scratch ${FUZZ_MUTATIONS})
  string(TIMESTAMP b "%s")
  math(EXPR dt "${b} - ${a}")
  message(STATUS "fuzz_replay (${FUZZ_MUTATIONS} mutations per seed) under ASan+UBSan: clean, ${dt} s")
endif()
message(STATUS "sanitizers: ${FOLDERS} clean")
