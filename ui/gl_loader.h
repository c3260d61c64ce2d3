#pragma once
// The OpenGL 3.3 functions the viewer uses (the blit and the ImGui backend), as pointers loaded from
// whichever context is current: glfwGetProcAddress for the window, OSMesaGetProcAddress offscreen.
// Nothing links a GL library, so the window (GLX) and the screenshots (OSMesa) share one code path.
#include <string>

#include "imgui_impl_opengl3_loader.h"  // GL types, constants and the imgl3wProcs table behind gl* macros
#include "ui/gl_proc.h"

#ifndef GL_NEAREST
#define GL_NEAREST 0x2600
#endif
#ifndef GL_RGBA8
#define GL_RGBA8 0x8058
#endif
#ifndef GL_CLAMP_TO_EDGE
#define GL_CLAMP_TO_EDGE 0x812F
#endif
#ifndef GL_TEXTURE_WRAP_S
#define GL_TEXTURE_WRAP_S 0x2802
#endif
#ifndef GL_TEXTURE_WRAP_T
#define GL_TEXTURE_WRAP_T 0x2803
#endif
#ifndef GL_UNPACK_ALIGNMENT
#define GL_UNPACK_ALIGNMENT 0x0CF5
#endif
#ifndef GL_ZERO
#define GL_ZERO 0
#endif
#ifndef GL_ONE
#define GL_ONE 1
#endif
#ifndef GL_RENDERER
#define GL_RENDERER 0x1F01
#endif
#ifndef GL_FRAMEBUFFER
#define GL_FRAMEBUFFER 0x8D40
#endif
#ifndef GL_COLOR_ATTACHMENT0
#define GL_COLOR_ATTACHMENT0 0x8CE0
#endif
#ifndef GL_FRAMEBUFFER_COMPLETE
#define GL_FRAMEBUFFER_COMPLETE 0x8CD5
#endif

namespace corridor::ui {

// Functions outside imgl3w's list.
struct GlExtraFunctions {
  void (*drawArrays)(GLenum mode, GLint first, GLsizei count) = nullptr;
  void (*finish)() = nullptr;
  void (*uniform4f)(GLint location, GLfloat v0, GLfloat v1, GLfloat v2, GLfloat v3) = nullptr;
  void (*texSubImage2D)(GLenum target, GLint level, GLint x, GLint y, GLsizei width, GLsizei height,
                        GLenum format, GLenum type, const void* pixels) = nullptr;
  // Framebuffer objects (the cached panel texture).
  void (*genFramebuffers)(GLsizei n, GLuint* framebuffers) = nullptr;
  void (*deleteFramebuffers)(GLsizei n, const GLuint* framebuffers) = nullptr;
  void (*bindFramebuffer)(GLenum target, GLuint framebuffer) = nullptr;
  void (*framebufferTexture2D)(GLenum target, GLenum attachment, GLenum textarget, GLuint texture,
                               GLint level) = nullptr;
  GLenum (*checkFramebufferStatus)(GLenum target) = nullptr;
};
extern GlExtraFunctions glExtra;

// Loads every pointer from the current context. Returns false with a one-line reason when a function
// is missing or the context is older than OpenGL 3.3.
bool loadGlFunctions(GlProcLookup lookup, std::string& error);

}  // namespace corridor::ui
