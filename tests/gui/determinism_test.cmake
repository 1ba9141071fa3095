# Two headless runs with the same arguments must write identical bytes.
#   cmake -DSIGHTLINE=exe -DOUT_DIR=d -DARGS="a|b" -P determinism_test.cmake
string(REPLACE "|" ";" args "${ARGS}")
file(MAKE_DIRECTORY "${OUT_DIR}")
foreach(i 1 2)
  file(REMOVE "${OUT_DIR}/determinism_${i}.png")
  execute_process(COMMAND "${SIGHTLINE}" --headless ${args} --screenshot "${OUT_DIR}/determinism_${i}.png"
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "run ${i} failed (exit ${rc}):\n${out}\n${err}")
  endif()
endforeach()
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files "${OUT_DIR}/determinism_1.png" "${OUT_DIR}/determinism_2.png"
                RESULT_VARIABLE same)
if(NOT same EQUAL 0)
  message(FATAL_ERROR "the two runs differ: ${OUT_DIR}/determinism_1.png vs determinism_2.png")
endif()
