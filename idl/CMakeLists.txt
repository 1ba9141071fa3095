# The wire contract. idl/sightline.idl is the only source; fastddsgen generates the C++ type
# support into the build tree at build time (never committed: its output is not reproducible
# byte for byte). Target: sightline_idl (generated types + Fast DDS, for dds/ and its tests).
find_package(fastrtps REQUIRED)   # also finds fastcdr
find_program(FASTDDSGEN_EXECUTABLE fastddsgen REQUIRED)
# Make the imported targets visible to dds/, tests/ and bench/ (siblings of this directory).
set_target_properties(fastrtps fastcdr PROPERTIES IMPORTED_GLOBAL TRUE)

set(SIGHTLINE_IDL_FILE ${CMAKE_CURRENT_SOURCE_DIR}/sightline.idl CACHE INTERNAL "The wire contract")

set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/fastdds)
set(wrapped_idl ${gen_dir}/sightline.idl)
# Created at configure time: a custom command's WORKING_DIRECTORY must exist before it runs, and
# only Ninja creates output folders itself (Unix Makefiles does not).
file(MAKE_DIRECTORY ${gen_dir})
set(gen_sources ${gen_dir}/sightline.cxx ${gen_dir}/sightlinePubSubTypes.cxx)
set(gen_headers ${gen_dir}/sightline.h ${gen_dir}/sightlinePubSubTypes.h)

add_custom_command(
  OUTPUT ${wrapped_idl}
  COMMAND ${CMAKE_COMMAND} -DIN=${SIGHTLINE_IDL_FILE} -DOUT=${wrapped_idl}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/wrap_module.cmake
  DEPENDS ${SIGHTLINE_IDL_FILE} ${CMAKE_CURRENT_SOURCE_DIR}/wrap_module.cmake
  COMMENT "Preparing sightline.idl for fastddsgen (C++ namespace sightline::wire)"
  VERBATIM)
add_custom_command(
  OUTPUT ${gen_sources} ${gen_headers}
  COMMAND ${FASTDDSGEN_EXECUTABLE} -replace -cs -d ${gen_dir} ${wrapped_idl}
  DEPENDS ${wrapped_idl}
  WORKING_DIRECTORY ${gen_dir}
  COMMENT "fastddsgen sightline.idl"
  VERBATIM)

add_library(sightline_idl STATIC ${gen_sources} ${gen_headers})
set_target_properties(sightline_idl PROPERTIES POSITION_INDEPENDENT_CODE ON)
# Generated code: no sightline_warnings; its headers are system headers for our code.
target_include_directories(sightline_idl SYSTEM PUBLIC ${gen_dir})
target_link_libraries(sightline_idl PUBLIC fastrtps fastcdr)

# The ROS 2 messages of --ros2 (idl/ros2_msgs.idl, Jazzy's definitions). Their C++ lives in the
# ROS names' own namespaces (nav_msgs::msg::dds_, ...), which collide with nothing of ours, so
# fastddsgen's type names are already the ones ROS 2 registers. Target: sightline_ros2_idl.
set(ros2_idl ${CMAKE_CURRENT_SOURCE_DIR}/ros2_msgs.idl)
set(ros2_gen_dir ${CMAKE_CURRENT_BINARY_DIR}/fastdds_ros2)
file(MAKE_DIRECTORY ${ros2_gen_dir})
set(ros2_gen_sources ${ros2_gen_dir}/ros2_msgs.cxx ${ros2_gen_dir}/ros2_msgsPubSubTypes.cxx)
set(ros2_gen_headers ${ros2_gen_dir}/ros2_msgs.h ${ros2_gen_dir}/ros2_msgsPubSubTypes.h)
add_custom_command(
  OUTPUT ${ros2_gen_sources} ${ros2_gen_headers}
  COMMAND ${FASTDDSGEN_EXECUTABLE} -replace -cs -d ${ros2_gen_dir} ${ros2_idl}
  DEPENDS ${ros2_idl}
  WORKING_DIRECTORY ${ros2_gen_dir}
  COMMENT "fastddsgen ros2_msgs.idl"
  VERBATIM)
add_library(sightline_ros2_idl STATIC ${ros2_gen_sources} ${ros2_gen_headers})
set_target_properties(sightline_ros2_idl PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(sightline_ros2_idl SYSTEM PUBLIC ${ros2_gen_dir})
target_link_libraries(sightline_ros2_idl PUBLIC fastrtps fastcdr)
