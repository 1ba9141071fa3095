# The figures in docs/figures/ are what scripts/figures.sh makes from the current code:
#   cmake -DSCRIPT=figures.sh -DBUILD_DIR=d -DOUT_DIR=d -DFIGURES_DIR=d -DCOMPARE=exe -P figures_test.cmake
# Regenerates every figure into OUT_DIR and compares each with the committed one (same
# tolerance as the GUI goldens). A law or scenario change that moves a curve fails here until
# the figures are regenerated (scripts/figures.sh) and looked at.
file(REMOVE_RECURSE "${OUT_DIR}")
file(MAKE_DIRECTORY "${OUT_DIR}")
execute_process(COMMAND bash "${SCRIPT}" "${BUILD_DIR}" "${OUT_DIR}"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "figures.sh failed (exit ${rc}):\n${out}\n${err}")
endif()
file(GLOB committed RELATIVE "${FIGURES_DIR}" "${FIGURES_DIR}/*.png")
file(GLOB made RELATIVE "${OUT_DIR}" "${OUT_DIR}/*.png")
list(LENGTH committed n_committed)
list(LENGTH made n_made)
if(n_committed LESS 16 OR NOT n_committed EQUAL n_made)
  message(FATAL_ERROR "figures.sh made ${n_made} figures, docs/figures holds ${n_committed} (expected >= 16, equal)")
endif()
set(failed "")
foreach(png IN LISTS committed)
  execute_process(COMMAND "${COMPARE}" "${OUT_DIR}/${png}" "${FIGURES_DIR}/${png}" 24 0.003
                  RESULT_VARIABLE rc OUTPUT_VARIABLE cout ERROR_VARIABLE cerr)
  message(STATUS "${png}: ${cout}${cerr}")
  if(NOT rc EQUAL 0)
    list(APPEND failed "${png}")
  endif()
endforeach()
if(failed)
  message(FATAL_ERROR "docs/figures out of date: ${failed}\nnew ones in ${OUT_DIR}; "
                      "regenerate with scripts/figures.sh after looking at them")
endif()
