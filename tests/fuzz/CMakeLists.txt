# libFuzzer targets (clang only, configured with -DSIGHTLINE_FUZZ=ON; scripts/test.sh runs each
# for a bounded time, see its "libFuzzer" pass). regressions/<target>/ holds inputs that once
# crashed or tripped a sanitizer; each is replayed by a test of this build.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SIGHTLINE_FUZZ needs clang (CC=clang CXX=clang++)")
endif()
add_executable(fuzz_scenario_yaml scenario_yaml_fuzz.cpp)
target_link_libraries(fuzz_scenario_yaml PRIVATE sightline_core sightline_warnings)
target_link_options(fuzz_scenario_yaml PRIVATE -fsanitize=fuzzer)
set(fuzz_targets fuzz_scenario_yaml)
if(SIGHTLINE_WITH_DDS)
  add_executable(fuzz_command_cdr command_cdr_fuzz.cpp)
  target_link_libraries(fuzz_command_cdr PRIVATE sightline_dds sightline_warnings)
  target_link_options(fuzz_command_cdr PRIVATE -fsanitize=fuzzer)
  add_executable(make_command_seeds make_command_seeds.cpp)
  target_link_libraries(make_command_seeds PRIVATE sightline_dds sightline_warnings)
  list(APPEND fuzz_targets fuzz_command_cdr)
endif()
foreach(t IN LISTS fuzz_targets)
  string(REPLACE "fuzz_" "" name ${t})
  add_test(NAME fuzz.regressions_${name}
           COMMAND ${CMAKE_COMMAND} -DFUZZER=$<TARGET_FILE:${t}> -DDIR=${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/replay.cmake)
  set_tests_properties(fuzz.regressions_${name} PROPERTIES LABELS "fuzz")
endforeach()
