# Two headless runs must write identical bytes: with the same arguments, or (ARGS2) with
# arguments that must not matter, such as where the scenario file lives.
#   cmake -DSIGHTLINE=exe -DOUT_DIR=d -DARGS="a|b" [-DARGS2="a|c"] [-DTAG=name] -P determinism_test.cmake
if(NOT ARGS2)
  set(ARGS2 "${ARGS}")
endif()
if(NOT TAG)
  set(TAG determinism)
endif()
file(MAKE_DIRECTORY "${OUT_DIR}")
foreach(i 1 2)
  if(i EQUAL 1)
    string(REPLACE "|" ";" args "${ARGS}")
  else()
    string(REPLACE "|" ";" args "${ARGS2}")
  endif()
  file(REMOVE "${OUT_DIR}/${TAG}_${i}.png")
  execute_process(COMMAND "${SIGHTLINE}" --headless ${args} --screenshot "${OUT_DIR}/${TAG}_${i}.png"
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "run ${i} failed (exit ${rc}):\n${out}\n${err}")
  endif()
endforeach()
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files "${OUT_DIR}/${TAG}_1.png" "${OUT_DIR}/${TAG}_2.png"
                RESULT_VARIABLE same)
if(NOT same EQUAL 0)
  message(FATAL_ERROR "the two runs differ: ${OUT_DIR}/${TAG}_1.png vs ${TAG}_2.png")
endif()
