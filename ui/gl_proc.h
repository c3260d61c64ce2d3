#pragma once
// How the viewer asks the current OpenGL context for a function (glfwGetProcAddress,
// OSMesaGetProcAddress), without pulling in any GL header.
namespace corridor::ui {
using GlProc = void (*)();
using GlProcLookup = GlProc (*)(const char* name);
}  // namespace corridor::ui
