// The one place the UI includes OpenGL: core-profile 3.3 prototypes (GLVND's libGL
// exports them; GL_GLEXT_PROTOTYPES comes from the panopose_imgui target).
// Include GLFW after this with GLFW_INCLUDE_NONE, as ui/gl_window.cc does.
#pragma once

#include <GL/glcorearb.h>
