add_executable(sightline-sim sightline_sim.cpp)
target_link_libraries(sightline-sim PRIVATE sightline_core CLI11::CLI11 sightline_warnings)
