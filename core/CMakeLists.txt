# Pure math and simulation: Eigen, yaml-cpp (scenario files) and fmt (messages) only.
add_library(sightline_core STATIC
  actuators.cpp
  command.cpp
  csv.cpp
  estimate.cpp
  laws.cpp
  lee_se3.cpp
  vnhc_station.cpp
  gains.cpp
  comparison.cpp
  metrics.cpp
  runner.cpp
  sample_ring.cpp
  scenario.cpp
  session.cpp
  simulation.cpp
  sweep.cpp
)
target_include_directories(sightline_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sightline_core
  PUBLIC Eigen3::Eigen fmt::fmt Threads::Threads
  PRIVATE yaml-cpp sightline_warnings)
