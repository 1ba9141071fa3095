add_executable(core_bench ${CMAKE_CURRENT_LIST_DIR}/core_bench.cpp)
target_link_libraries(core_bench PRIVATE sightline_core benchmark::benchmark sightline_warnings)
# The end-to-end sweep benchmarks spawn the tools themselves.
target_compile_definitions(core_bench PRIVATE SIGHTLINE_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
add_dependencies(core_bench sightline-sweep sightline-sim)
