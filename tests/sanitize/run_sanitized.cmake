# Configure the project's tests in ${WORK} with ASan+UBSan, build test_<folder> for each of
# ${FOLDERS} and run it; a sanitizer report aborts the executable (-fno-sanitize-recover=all),
# which fails this script. Leak checking is off: LeakSanitizer needs ptrace, which sandboxes
# and containers often forbid; the address and UB checks do not.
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
set(flags "-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -O1 -g")
run(${CMAKE_COMMAND} -S ${HFDEM_SRC} -B ${WORK} -DCMAKE_BUILD_TYPE=None
    "-DCMAKE_CXX_FLAGS=${flags}" -DHFDEM_BUILD_EXAMPLES=OFF -DHFDEM_BUILD_BENCH=OFF
    -DHFDEM_INSIDE_SANITIZER_BUILD=ON)
set(targets)
foreach(f ${FOLDERS})
  list(APPEND targets test_${f})
endforeach()
run(${CMAKE_COMMAND} --build ${WORK} -j2 --target ${targets})
set(ENV{ASAN_OPTIONS} "detect_leaks=0:abort_on_error=0:halt_on_error=1")
set(ENV{UBSAN_OPTIONS} "print_stacktrace=1:halt_on_error=1")
set(ENV{OMP_NUM_THREADS} "1")
foreach(f ${FOLDERS})
  message(STATUS "running test_${f} under ASan+UBSan")
  run(${WORK}/tests/test_${f})
endforeach()
message(STATUS "sanitizers: ${FOLDERS} clean")
