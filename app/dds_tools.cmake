# sightline-echo and sightline-cmd (DESIGN.md Sec. 3), included from app/CMakeLists.txt when
# SIGHTLINE_WITH_DDS is ON.
add_executable(sightline-echo ${CMAKE_CURRENT_LIST_DIR}/sightline_echo.cpp)
target_link_libraries(sightline-echo PRIVATE sightline_dds sightline_app_options sightline_warnings)

add_executable(sightline-cmd ${CMAKE_CURRENT_LIST_DIR}/sightline_cmd.cpp)
target_link_libraries(sightline-cmd PRIVATE sightline_dds sightline_app_options sightline_warnings)
