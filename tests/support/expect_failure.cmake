# cmake -DEXE=exe [-DARG=arg] -DEXPECT_RC=N -DEXPECT_OUTPUT=regex -P expect_failure.cmake
# Passes only when EXE [ARG] exits with exactly EXPECT_RC (a crash or a pass fails it) and its
# output matches EXPECT_OUTPUT: the check that the test runner itself can fail.
if(DEFINED ARG)
  execute_process(COMMAND "${EXE}" "${ARG}" RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
else()
  execute_process(COMMAND "${EXE}" RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
endif()
if(NOT rc STREQUAL "${EXPECT_RC}")
  message(FATAL_ERROR "`${EXE} ${ARG}` exited with ${rc}, expected ${EXPECT_RC}\n${out}${err}")
endif()
if(NOT "${out}${err}" MATCHES "${EXPECT_OUTPUT}")
  message(FATAL_ERROR "the output of `${EXE} ${ARG}` does not match `${EXPECT_OUTPUT}`:\n${out}${err}")
endif()
