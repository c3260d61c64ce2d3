// Dear ImGui's OpenGL3 backend, compiled here with IMGUI_IMPL_OPENGL_LOADER_CUSTOM so its gl* calls
// go through gl_loader's table (see ui/CMakeLists.txt for why the prebuilt copy is not used).
#include "ui/gl_loader.h"
#include IMGUI_OPENGL3_BACKEND_SOURCE
