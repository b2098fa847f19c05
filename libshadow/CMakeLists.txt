# libshadow: the renderer (OpenGL 4.5 through EGL or GLFW, Embree reference). Filled by issue 4.
