# Cross-vendor interop (label "interop"): a C program built with Cyclone DDS from the same
# idl/sightline.idl (Cyclone's idlc, at build time) reads sightline/state from a Fast DDS sim
# and has a command accepted by it.
find_package(CycloneDDS REQUIRED)   # cyclonedds-dev; provides idlc_generate() and CycloneDDS::ddsc

idlc_generate(TARGET sightline_cyclone_types FILES ${SIGHTLINE_IDL_FILE} DEFAULT_EXTENSIBILITY final)

add_executable(interop_cyclone interop_cyclone.c)
target_link_libraries(interop_cyclone PRIVATE sightline_cyclone_types CycloneDDS::ddsc m)
target_compile_options(interop_cyclone PRIVATE -Wall -Wextra -Wpedantic)

find_program(BASH bash REQUIRED)
foreach(kind helper sim)
  if(kind STREQUAL "helper")
    set(sim_cmd $<TARGET_FILE:dds_test_sim>)
  else()
    set(sim_cmd $<TARGET_FILE:sightline-sim>)
  endif()
  add_test(NAME interop.cyclone_${kind}
    COMMAND ${BASH} ${CMAKE_CURRENT_SOURCE_DIR}/interop_cyclone.sh ${sim_cmd} $<TARGET_FILE:interop_cyclone>)
  set_tests_properties(interop.cyclone_${kind} PROPERTIES LABELS "interop;dds" TIMEOUT 90)
endforeach()

# ROS 2 interop (sightline-sim --ros2): a Cyclone DDS reader with the test's own IDL of the ROS 2
# Jazzy messages (ros2_msgs.idl, written from the .msg files, not the sim's) checks every ROS topic
# against sightline/state of the same step.
idlc_generate(TARGET sightline_ros2_cyclone_types FILES ${CMAKE_CURRENT_SOURCE_DIR}/ros2_msgs.idl DEFAULT_EXTENSIBILITY final)

add_executable(interop_ros2 interop_ros2.c)
target_link_libraries(interop_ros2 PRIVATE sightline_ros2_cyclone_types sightline_cyclone_types CycloneDDS::ddsc m)
target_compile_options(interop_ros2 PRIVATE -Wall -Wextra -Wpedantic)

foreach(variant default namespaced)
  add_test(NAME interop.ros2_${variant}
    COMMAND ${BASH} ${CMAKE_CURRENT_SOURCE_DIR}/interop_ros2.sh $<TARGET_FILE:sightline-sim> $<TARGET_FILE:interop_ros2> ${variant})
  set_tests_properties(interop.ros2_${variant} PROPERTIES LABELS "interop;dds" TIMEOUT 120)
endforeach()
