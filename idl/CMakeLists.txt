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
set(gen_sources ${gen_dir}/sightline.cxx ${gen_dir}/sightlinePubSubTypes.cxx)
set(gen_headers ${gen_dir}/sightline.h ${gen_dir}/sightlinePubSubTypes.h)

add_custom_command(
  OUTPUT ${wrapped_idl}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${gen_dir}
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
