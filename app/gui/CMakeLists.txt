# sightline: the Dear ImGui / OpenGL 3.3 front end (windowed through GLFW, headless through EGL).
# Everything but main() lives in sightline_gui so that tests and benchmarks drive the same code.
set(OpenGL_GL_PREFERENCE GLVND)
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
find_package(glfw3 3.3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SIGHTLINE_IMGUI REQUIRED IMPORTED_TARGET imgui)   # Debian libimgui-dev 1.86
pkg_check_modules(SIGHTLINE_STB REQUIRED IMPORTED_TARGET stb)       # libstb-dev (stb_image_write)

# Shaders are embedded at build time: shaders/*.glsl -> <build>/generated/sightline/gui/shaders.hpp
set(shader_dir ${PROJECT_SOURCE_DIR}/shaders)
file(GLOB shader_sources CONFIGURE_DEPENDS ${shader_dir}/*.glsl)
set(generated_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(shader_header ${generated_dir}/sightline/gui/shaders.hpp)
add_custom_command(
  OUTPUT ${shader_header}
  COMMAND ${CMAKE_COMMAND} -DSHADER_DIR=${shader_dir} -DOUTPUT=${shader_header}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_shaders.cmake
  DEPENDS ${shader_sources} ${CMAKE_CURRENT_SOURCE_DIR}/embed_shaders.cmake
  COMMENT "Embedding shaders/*.glsl"
  VERBATIM)
add_custom_target(sightline_gui_shaders DEPENDS ${shader_header})

add_library(sightline_gui STATIC
  app.cpp
  camera.cpp
  controls.cpp
  egl_context.cpp
  framebuffer.cpp
  glfw_window.cpp
  history.cpp
  image.cpp
  local_link.cpp
  panels.cpp
  plot.cpp
  renderer.cpp
  sweep_map.cpp
  sweep_panel.cpp
  trail.cpp
  ui_context.cpp
)
add_dependencies(sightline_gui sightline_gui_shaders)
target_include_directories(sightline_gui PUBLIC ${PROJECT_SOURCE_DIR} ${generated_dir})
target_compile_definitions(sightline_gui PUBLIC GL_GLEXT_PROTOTYPES GLFW_INCLUDE_NONE)
if(SIGHTLINE_SANITIZE)
  # Mesa under ASan: keep the DRI driver loaded across eglTerminate (DESIGN.md, Sanitizer facts).
  target_compile_definitions(sightline_gui PRIVATE SIGHTLINE_SANITIZER_BUILD=1)
endif()
target_link_libraries(sightline_gui
  PUBLIC sightline_app_options sightline_core PkgConfig::SIGHTLINE_IMGUI glfw OpenGL::OpenGL OpenGL::EGL
         PkgConfig::SIGHTLINE_STB ${CMAKE_DL_LIBS}
  PRIVATE sightline_warnings)

if(SIGHTLINE_WITH_DDS AND TARGET sightline_dds)
  target_sources(sightline_gui PRIVATE remote_link.cpp)
  target_link_libraries(sightline_gui PUBLIC sightline_dds)
  target_compile_definitions(sightline_gui PUBLIC SIGHTLINE_GUI_HAVE_DDS=1)
elseif(SIGHTLINE_WITH_DDS)
  message(WARNING "sightline: target sightline_dds not available; --connect is disabled")
endif()

add_executable(sightline main.cpp)
target_link_libraries(sightline PRIVATE sightline_gui sightline_warnings)
