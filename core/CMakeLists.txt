# Pure math and simulation: Eigen, yaml-cpp (scenario files) and fmt (messages) only.
# Grouped by what they are: the vehicle and its integration, the laws, one run, many runs.
add_library(sightline_core STATIC
  vehicle/actuators.cpp
  vehicle/estimate.cpp
  laws/laws.cpp
  laws/gains.cpp
  laws/lee_se3.cpp
  laws/metrics.cpp
  laws/vnhc_station.cpp
  run/command.cpp
  run/csv.cpp
  run/runner.cpp
  run/sample_ring.cpp
  run/scenario.cpp
  run/session.cpp
  run/simulation.cpp
  batch/comparison.cpp
  batch/fleet.cpp
  batch/sweep.cpp
)
# The fleet's tile loops call sqrt; without errno to set it is one instruction and they vectorise.
# The rotor allocation's selects become blends only if GCC may compute both sides, a division
# among them: -fno-trapping-math (no FP exception is ever enabled; every result rounds as before).
# lee-se3's loop body holds its jets (9 doubles each) in registers only if GCC may scalarise
# aggregates that large. Not in sanitizer builds: there, scalarised and instrumented, the file
# took GCC 12 over 15 minutes and 7 GB (6 minutes and 2 GB without; speed is not their point).
set(_fleet_options -fno-math-errno -fno-trapping-math)
if(NOT SIGHTLINE_SANITIZE)
  list(APPEND _fleet_options $<$<CXX_COMPILER_ID:GNU>:--param=sra-max-scalarization-size-Ospeed=512>)
endif()
set_source_files_properties(batch/fleet.cpp PROPERTIES COMPILE_OPTIONS "${_fleet_options}")
target_include_directories(sightline_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sightline_core
  PUBLIC Eigen3::Eigen fmt::fmt Threads::Threads
  PRIVATE yaml-cpp sightline_warnings)
