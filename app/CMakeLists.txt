# Flags shared by the simulator and the GUI.
add_library(sightline_app_options STATIC sim_options.cpp shutdown.cpp)
target_link_libraries(sightline_app_options PUBLIC sightline_core CLI11::CLI11 PRIVATE sightline_warnings)

add_executable(sightline-compare sightline_compare.cpp)
target_link_libraries(sightline-compare PRIVATE sightline_app_options sightline_warnings)

add_executable(sightline-sweep sightline_sweep.cpp)
target_link_libraries(sightline-sweep PRIVATE sightline_app_options sightline_warnings)

add_executable(sightline-sim sightline_sim.cpp)
target_link_libraries(sightline-sim PRIVATE sightline_app_options sightline_warnings)
if(SIGHTLINE_WITH_DDS)
  target_link_libraries(sightline-sim PRIVATE sightline_dds)
  target_compile_definitions(sightline-sim PRIVATE SIGHTLINE_HAVE_DDS=1)
  include(dds_tools.cmake)   # sightline-echo, sightline-cmd
endif()
if(SIGHTLINE_WITH_GUI)
  add_subdirectory(gui)      # sightline
endif()
