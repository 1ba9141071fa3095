# The Fast DDS layer: participant + QoS profiles, core <-> wire conversion, the sim side
# (SimBridge; Ros2Bridge for --ros2) and the client side (RemoteVehicle). Target: sightline_dds.
#
# QoS profiles: dds/sightline_qos.xml is the shipped profile file. Its text is compiled into
# the library (configure_file below) and loaded with load_XML_profiles_string, so binaries
# find it without any runtime search path; DdsOptions::qos_file loads an edited copy instead.
# An edit of the XML re-runs the configure step (file(READ) alone would leave the old text in).
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sightline_qos.xml)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/sightline_qos.xml SIGHTLINE_QOS_XML_TEXT)
if(SIGHTLINE_QOS_XML_TEXT MATCHES "\\)SLQOSXML")
  message(FATAL_ERROR "sightline_qos.xml must not contain the raw-string delimiter")
endif()
configure_file(qos_xml.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/qos_xml.cpp @ONLY)
set(SIGHTLINE_QOS_FILE ${CMAKE_CURRENT_SOURCE_DIR}/sightline_qos.xml CACHE INTERNAL "Shipped QoS profiles")

find_package(OpenSSL REQUIRED)  # libssl-dev: the enclave checks of dds/security.cpp
add_library(sightline_dds STATIC
  convert.cpp
  participant.cpp
  remote_vehicle.cpp
  ros2_bridge.cpp
  security.cpp
  sim_bridge.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/qos_xml.cpp
)
target_link_libraries(sightline_dds
  PUBLIC sightline_core sightline_idl fastrtps fastcdr Threads::Threads
  PRIVATE sightline_ros2_idl OpenSSL::SSL OpenSSL::Crypto fmt::fmt sightline_warnings)
