find_package(GTest REQUIRED)
include(GoogleTest)

# Core tests (label "core"; the Runner/ring tests also carry "tsan").
include(core_tests.cmake)

if(SIGHTLINE_WITH_DDS)
  add_subdirectory(dds)
  add_subdirectory(interop)
endif()
if(SIGHTLINE_WITH_GUI)
  add_subdirectory(gui)
endif()
if(SIGHTLINE_FUZZ)
  add_subdirectory(fuzz)
endif()
