# Core unit tests: one binary for the math (label core), one for the threaded pieces (label
# tsan: the CI also runs it under ThreadSanitizer),
# one that drives sightline-sim as a user would.
add_executable(core_math_tests
  core/csv_test.cpp
  core/damping_test.cpp
  core/erratum_test.cpp
  core/flight_laws_test.cpp
  core/gains_test.cpp
  core/generic_solver_test.cpp
  core/integrator_test.cpp
  core/orbit_test.cpp
  core/scenario_test.cpp
  core/seq_gaps_test.cpp
  core/estimate_test.cpp
  core/real_vehicle_test.cpp
  core/rotor_test.cpp
  core/station_test.cpp
  core/sweep_test.cpp
  core/fleet_test.cpp
)
target_link_libraries(core_math_tests PRIVATE sightline_core GTest::gtest_main sightline_warnings)
target_include_directories(core_math_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(core_math_tests PRIVATE SIGHTLINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(core_math_tests PROPERTIES LABELS "core" DISCOVERY_TIMEOUT 60)

add_executable(core_thread_tests
  core/runner_test.cpp
  core/sample_ring_test.cpp
)
target_link_libraries(core_thread_tests PRIVATE sightline_core GTest::gtest_main sightline_warnings)
target_include_directories(core_thread_tests PRIVATE ${PROJECT_SOURCE_DIR})
gtest_discover_tests(core_thread_tests PROPERTIES LABELS "tsan" DISCOVERY_TIMEOUT 60)

add_executable(sim_cli_tests core/sim_cli_test.cpp)
target_link_libraries(sim_cli_tests PRIVATE sightline_core GTest::gtest_main sightline_warnings)
target_include_directories(sim_cli_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(sim_cli_tests PRIVATE
  SIGHTLINE_SIM_BIN="$<TARGET_FILE:sightline-sim>" SIGHTLINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SIGHTLINE_COMPARE_BIN="$<TARGET_FILE:sightline-compare>" SIGHTLINE_SWEEP_BIN="$<TARGET_FILE:sightline-sweep>")
add_dependencies(sim_cli_tests sightline-sim sightline-compare sightline-sweep)
gtest_discover_tests(sim_cli_tests PROPERTIES LABELS "cli" DISCOVERY_TIMEOUT 60)

# sightline-sweep's workers under ThreadSanitizer (the tsan pass builds every target with it).
add_test(NAME sweep.ThreadsShareNothing
  COMMAND sightline-sweep ${CMAKE_CURRENT_SOURCE_DIR}/core/sweep_threads.yaml --out ${CMAKE_CURRENT_BINARY_DIR}/sweep_threads
          --threads 4 -q)
set_tests_properties(sweep.ThreadsShareNothing PROPERTIES LABELS "tsan;cli" TIMEOUT 300)
