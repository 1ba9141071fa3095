# Runs a command and checks its exit code, that an expected file appeared, and that its output
# matches a regular expression.
#   cmake -DCOMMAND="a|b|c" -DEXPECT_RC=n [-DEXPECT_FILE=path] [-DEXPECT_OUTPUT=regex]
#         [-DWORKDIR=dir] -P run_check.cmake
string(REPLACE "|" ";" cmd "${COMMAND}")
if(NOT WORKDIR)
  set(WORKDIR "${CMAKE_CURRENT_BINARY_DIR}")
endif()
file(MAKE_DIRECTORY "${WORKDIR}")
if(EXPECT_FILE)
  file(REMOVE "${EXPECT_FILE}")
endif()
execute_process(COMMAND ${cmd} WORKING_DIRECTORY "${WORKDIR}" RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT "${rc}" STREQUAL "${EXPECT_RC}")
  message(FATAL_ERROR "exit ${rc}, expected ${EXPECT_RC}:\n${out}\n${err}")
endif()
if(EXPECT_FILE AND NOT EXISTS "${EXPECT_FILE}")
  message(FATAL_ERROR "${EXPECT_FILE} was not written:\n${out}\n${err}")
endif()
if(EXPECT_OUTPUT AND NOT "${out}${err}" MATCHES "${EXPECT_OUTPUT}")
  message(FATAL_ERROR "output does not match '${EXPECT_OUTPUT}':\n${out}\n${err}")
endif()
message(STATUS "${out}${err}")
