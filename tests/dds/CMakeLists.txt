# DDS layer tests (label "dds"; those run under ThreadSanitizer also carry "tsan").
# Every test uses a test-unique domain id (dds_test_util.hpp / the scripts derive it from the
# process id) and leaves no /dev/shm/fastrtps_* behind (checked by the script tests).
set(_tsan_shim "")
set(_test_env "")
if(SIGHTLINE_SANITIZE MATCHES "thread")
  # DESIGN.md "Sanitizer facts": makes Fast DDS's pthread_mutex_clocklock visible to TSan.
  # TSan test binaries only; not a suppression.
  set(_tsan_shim ${CMAKE_CURRENT_SOURCE_DIR}/tsan_clocklock_shim.c)
  # Fast DDS-internal lock-order reports only (see the file); data races are never suppressed.
  # Appended to the caller's TSAN_OPTIONS, so scripts/test.sh's log_path (where it looks for
  # reports) stays in force.
  set(_test_env "TSAN_OPTIONS=string_append::suppressions=${CMAKE_CURRENT_SOURCE_DIR}/tsan.supp:second_deadlock_stack=1")
endif()

function(sightline_dds_gtest name)
  add_executable(${name} ${name}.cpp ${_tsan_shim})
  target_link_libraries(${name} PRIVATE sightline_dds GTest::gtest_main sightline_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  # gtest_add_tests (configure-time scan) rather than gtest_discover_tests: the latter flattens
  # PROPERTIES lists, so LABELS "dds;tsan" would lose its second label (CMake 3.25).
  gtest_add_tests(TARGET ${name} TEST_PREFIX "dds." TEST_LIST _tests)
  set_tests_properties(${_tests} PROPERTIES LABELS "dds;tsan" TIMEOUT 120 ENVIRONMENT_MODIFICATION "${_test_env}")
endfunction()

sightline_dds_gtest(dds_pubsub_test)
sightline_dds_gtest(dds_command_test)
sightline_dds_gtest(arrival_predictor_test)
sightline_dds_gtest(ros2_test)
target_link_libraries(ros2_test PRIVATE sightline_ros2_idl)  # the reader side of the in-process check
target_compile_definitions(dds_command_test PRIVATE SIGHTLINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Stand-in for `sightline-sim --realtime --dds` built from Runner + SimBridge (see the file).
add_executable(dds_test_sim dds_test_sim.cpp ${_tsan_shim})
target_link_libraries(dds_test_sim PRIVATE sightline_dds sightline_app_options sightline_warnings)

# Commands at a steady rate, answers counted: scripts/soak.sh and dds.e2e_storm.
add_executable(soak_commander soak_commander.cpp ${_tsan_shim})
target_link_libraries(soak_commander PRIVATE sightline_dds sightline_app_options sightline_warnings)

# The end-to-end scripts run beside other tests: each has its own domain, waits for conditions,
# and (as root) has a /dev/shm of its own (tests/dds/e2e_lib.sh). RUN_SERIAL only where a test
# measures step lateness against its own quiet value (the storm, a killed reader's lateness:
# label "timing", which scripts/test.sh runs with its background builds stopped).

# End to end across processes: sim CSV == echo CSV, and sightline-cmd exit codes.
# *_helper runs against dds_test_sim, *_sim against the real sightline-sim.
find_program(BASH bash REQUIRED)
foreach(kind helper sim)
  if(kind STREQUAL "helper")
    set(sim_cmd $<TARGET_FILE:dds_test_sim>)
    set(mode "")
  else()
    set(sim_cmd $<TARGET_FILE:sightline-sim>)
    set(mode batch)
  endif()
  add_test(NAME dds.e2e_echo_csv_${kind}
    COMMAND ${BASH} ${CMAKE_CURRENT_SOURCE_DIR}/e2e_echo_csv.sh ${sim_cmd} $<TARGET_FILE:sightline-echo> ${mode})
  add_test(NAME dds.e2e_cmd_${kind}
    COMMAND ${BASH} ${CMAKE_CURRENT_SOURCE_DIR}/e2e_cmd.sh ${sim_cmd} $<TARGET_FILE:sightline-cmd>
            $<TARGET_FILE:sightline-echo>)
  set_tests_properties(dds.e2e_echo_csv_${kind} dds.e2e_cmd_${kind} PROPERTIES LABELS "dds;e2e" TIMEOUT 90)
endforeach()
# A reader running before a batch sim starts gets every row; a late one says where it starts.
add_test(NAME dds.e2e_batch_start
  COMMAND ${BASH} ${CMAKE_CURRENT_SOURCE_DIR}/e2e_batch_start.sh $<TARGET_FILE:sightline-sim> $<TARGET_FILE:sightline-echo>)
set_tests_properties(dds.e2e_batch_start PROPERTIES LABELS "dds;e2e" TIMEOUT 180)
# Three sims on one domain: an echo of all, and commands that reach only the vehicle they name.
add_test(NAME dds.e2e_fleet
  COMMAND ${BASH} ${CMAKE_CURRENT_SOURCE_DIR}/e2e_fleet.sh $<TARGET_FILE:sightline-sim> $<TARGET_FILE:sightline-cmd>
          $<TARGET_FILE:sightline-echo>)
set_tests_properties(dds.e2e_fleet PROPERTIES LABELS "dds;e2e" TIMEOUT 120)
# A sim and an echo through a Fast DDS Discovery Server (fast-discovery-server, fastdds-tools).
add_test(NAME dds.e2e_discovery_server
  COMMAND ${BASH} ${CMAKE_CURRENT_SOURCE_DIR}/e2e_discovery_server.sh $<TARGET_FILE:sightline-sim>
          $<TARGET_FILE:sightline-echo>)
set_tests_properties(dds.e2e_discovery_server PROPERTIES LABELS "dds;e2e" TIMEOUT 90)
# --ros2 with no reader: the bridge publishes at its rate and costs the sim next to nothing.
add_test(NAME dds.e2e_ros2_cost COMMAND ${BASH} ${CMAKE_CURRENT_SOURCE_DIR}/e2e_ros2_cost.sh $<TARGET_FILE:sightline-sim>)
set_tests_properties(dds.e2e_ros2_cost PROPERTIES LABELS "dds;e2e" TIMEOUT 60)
# DDS Security: a keystore from scripts/keystore.sh; who may command, who may read, and every
# bad enclave refused at start (exit 2, naming the file).
if(TARGET sightline)
  add_test(NAME dds.e2e_security
    COMMAND ${BASH} ${CMAKE_CURRENT_SOURCE_DIR}/e2e_security.sh $<TARGET_FILE:sightline-sim> $<TARGET_FILE:sightline-cmd>
            $<TARGET_FILE:sightline-echo> $<TARGET_FILE:sightline> ${PROJECT_SOURCE_DIR}/scripts/keystore.sh)
  set_tests_properties(dds.e2e_security PROPERTIES LABELS "dds;e2e" TIMEOUT 120
    ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan_security.supp:print_suppressions=0")
endif()
# Faults on the wire: DATA dropped by Fast DDS's test UDP transport (--fault-drop-data).
add_test(NAME dds.e2e_faults
  COMMAND ${BASH} ${CMAKE_CURRENT_SOURCE_DIR}/e2e_faults.sh $<TARGET_FILE:sightline-sim> $<TARGET_FILE:sightline-echo>
          $<TARGET_FILE:sightline-cmd>)
set_tests_properties(dds.e2e_faults PROPERTIES LABELS "dds;e2e" TIMEOUT 180)
if(SIGHTLINE_SANITIZE)
  set(_storm_sanitized sanitized)  # lateness bounds are not checked under a sanitizer
endif()
# Peers killed with SIGKILL: a reader under a real-time and a batch sim, and the sim under the
# GUI and an echo (tests/dds/e2e_kill.sh).
if(TARGET sightline)
  set(_kill_gui $<TARGET_FILE:sightline>)
else()
  set(_kill_gui "")
endif()
add_test(NAME dds.e2e_kill
  COMMAND ${BASH} ${CMAKE_CURRENT_SOURCE_DIR}/e2e_kill.sh $<TARGET_FILE:sightline-sim> $<TARGET_FILE:sightline-echo>
          $<TARGET_FILE:soak_commander> "${_kill_gui}" ${_storm_sanitized})
set_tests_properties(dds.e2e_kill PROPERTIES LABELS "dds;e2e;timing" TIMEOUT 240)
# A storm of 10 kHz commands from two processes (tests/dds/e2e_storm.sh). Not "e2e": its
# lateness bound is a measurement against the quiet value, which a busy-loop pass would skew.
add_test(NAME dds.e2e_storm
  COMMAND ${BASH} ${CMAKE_CURRENT_SOURCE_DIR}/e2e_storm.sh $<TARGET_FILE:sightline-sim> $<TARGET_FILE:soak_commander>
          ${_storm_sanitized})
set_tests_properties(dds.e2e_storm PROPERTIES LABELS "dds;storm;timing" TIMEOUT 180)
# Alone, where they measure: under a sanitizer the lateness bounds are not checked.
if(NOT SIGHTLINE_SANITIZE)
  set_tests_properties(dds.e2e_kill dds.e2e_storm PROPERTIES RUN_SERIAL TRUE)
endif()
# Two minutes of scripts/soak.sh (docs/reliability.md, "Soak").
add_test(NAME soak.two_minutes COMMAND ${BASH} ${PROJECT_SOURCE_DIR}/scripts/soak.sh 2 $<TARGET_FILE_DIR:sightline-sim>)
set_tests_properties(soak.two_minutes PROPERTIES LABELS "dds;soak" TIMEOUT 400)
