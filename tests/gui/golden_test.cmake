# Golden-image test of one headless scene:
#   cmake -DSIGHTLINE=exe -DCOMPARE=exe -DNAME=n -DGOLDEN_DIR=d -DOUT_DIR=d -DARGS="a|b|c"
#         -DTOLERANCE=t -DFRACTION=f -P golden_test.cmake
# Renders OUT_DIR/NAME.png (kept next to the build, for inspection when the test fails) and
# compares it with GOLDEN_DIR/NAME.png. With SIGHTLINE_UPDATE_GOLDENS=1 in the environment the
# golden is (re)written from the actual image instead.
string(REPLACE "|" ";" args "${ARGS}")
file(MAKE_DIRECTORY "${OUT_DIR}")
set(actual "${OUT_DIR}/${NAME}.png")
set(golden "${GOLDEN_DIR}/${NAME}.png")
file(REMOVE "${actual}")
execute_process(COMMAND "${SIGHTLINE}" --headless ${args} --screenshot "${actual}"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT EXISTS "${actual}")
  message(FATAL_ERROR "sightline failed (exit ${rc}):\n${out}\n${err}")
endif()
if("$ENV{SIGHTLINE_UPDATE_GOLDENS}" STREQUAL "1")
  file(COPY_FILE "${actual}" "${golden}")
  message(STATUS "updated golden ${golden}")
  return()
endif()
if(NOT EXISTS "${golden}")
  message(FATAL_ERROR "no golden ${golden}; create it with SIGHTLINE_UPDATE_GOLDENS=1 ctest -L gui -R golden\n"
                      "actual image: ${actual}")
endif()
execute_process(COMMAND "${COMPARE}" "${actual}" "${golden}" "${TOLERANCE}" "${FRACTION}"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message(STATUS "${out}${err}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${NAME}: differs from ${golden}\nactual image kept at ${actual}\n"
                      "regenerate (after checking it by eye) with SIGHTLINE_UPDATE_GOLDENS=1")
endif()
