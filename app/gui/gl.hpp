// The one place that includes OpenGL: core-profile prototypes (GL_GLEXT_PROTOTYPES comes from
// the command line, DESIGN.md "Rendering facts"), resolved by GLVND's libOpenGL.
#pragma once

#include <GL/glcorearb.h>
