# DDS benchmarks (not part of the test pass/fail; each run takes seconds). Included from
# bench/CMakeLists.txt when SIGHTLINE_WITH_DDS is ON. Figures and commands: docs/dds.md.
add_executable(dds_latency_bench ${CMAKE_CURRENT_LIST_DIR}/dds_latency_bench.cpp)
target_link_libraries(dds_latency_bench PRIVATE sightline_dds sightline_warnings)
target_compile_definitions(dds_latency_bench PRIVATE SIGHTLINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")  # scripts/keystore.sh
