# Runs one command and checks its exit status and output, for CLI tests:
#   cmake -DCMD="a;b;c" -DEXPECT_FAIL=ON|OFF -DREGEX="..." [-DWORKDIR=...] -P expect.cmake
if(NOT WORKDIR)
  set(WORKDIR .)
endif()
execute_process(COMMAND ${CMD} WORKING_DIRECTORY ${WORKDIR}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
set(all "${out}${err}")
if(EXPECT_FAIL AND rc EQUAL 0)
  message(FATAL_ERROR "expected a non-zero exit status, got 0; output:\n${all}")
endif()
if(NOT EXPECT_FAIL AND NOT rc EQUAL 0)
  message(FATAL_ERROR "exit status ${rc}; output:\n${all}")
endif()
if(REGEX AND NOT all MATCHES "${REGEX}")
  message(FATAL_ERROR "output does not match '${REGEX}':\n${all}")
endif()
message(STATUS "ok: exit ${rc}")
