// Sanitizer builds only: keep shared objects that graphics libraries dlopen (Mesa's DRI
// driver, GLFW's X11 helpers) mapped for the life of the process. Unloading them at
// eglTerminate / glfwTerminate hides the pointers their globals still hold, and LeakSanitizer
// then reports allocations from an "<unknown module>" that no suppression can match
// (DESIGN.md, sanitizer facts). Pinning changes nothing else: the libraries are unloaded at exit.
#pragma once

#ifdef SIGHTLINE_SANITIZER_BUILD
#include <dlfcn.h>
#include <link.h>

#include <cstring>

namespace sightline::gui {

// Pins every loaded object whose name ends with `suffix` ("" pins every dlopen-able one).
inline void pin_loaded_libraries(const char* suffix) {
  dl_iterate_phdr(
      [](dl_phdr_info* info, std::size_t, void* data) {
        const char* sfx = static_cast<const char*>(data);
        const char* name = info->dlpi_name;
        const std::size_t n = name ? std::strlen(name) : 0, m = std::strlen(sfx);
        if (n > 0 && n >= m && std::strcmp(name + n - m, sfx) == 0)
          dlopen(name, RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE);
        return 0;
      },
      const_cast<char*>(suffix));
}

}  // namespace sightline::gui
#endif
