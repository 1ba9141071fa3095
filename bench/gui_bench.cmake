# GUI benchmarks (included from bench/CMakeLists.txt when SIGHTLINE_WITH_GUI=ON).
#   build-gui/bin/gui_frame_bench   frame time at 1280x720 with 60 s of history; screenshot run wall time
add_executable(gui_frame_bench gui_frame_bench.cpp)
target_link_libraries(gui_frame_bench PRIVATE sightline_gui sightline_warnings)
target_compile_definitions(gui_frame_bench PRIVATE SIGHTLINE_GUI_BINARY="$<TARGET_FILE:sightline>")
add_dependencies(gui_frame_bench sightline)
