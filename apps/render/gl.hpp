#pragma once
// OpenGL 3.3 core entry points. The functions are linked straight from libOpenGL (glvnd), which
// dispatches to whichever context is current: an EGL one offscreen, a GLX one from GLFW.
#define GL_GLEXT_PROTOTYPES 1
#include <GL/glcorearb.h>
