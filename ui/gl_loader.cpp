// Instantiates imgl3w's function table (IMGL3W_IMPL) but fills it through loadGlFunctions, never
// through imgl3wInit's GLX-only lookup.
#define IMGL3W_IMPL
#include "ui/gl_loader.h"

namespace corridor::ui {

GlExtraFunctions glExtra;

bool loadGlFunctions(GlProcLookup lookup, std::string& error) {
  int status = imgl3wInit2(reinterpret_cast<GL3WGetProcAddressProc>(lookup));
  for (size_t i = 0; i < sizeof(imgl3wProcs.ptr) / sizeof(imgl3wProcs.ptr[0]); ++i)
    if (!imgl3wProcs.ptr[i]) {
      error = std::string("OpenGL function ") + proc_names[i] + " is not available";
      return false;
    }
  glExtra.drawArrays = reinterpret_cast<decltype(glExtra.drawArrays)>(lookup("glDrawArrays"));
  glExtra.finish = reinterpret_cast<decltype(glExtra.finish)>(lookup("glFinish"));
  glExtra.uniform4f = reinterpret_cast<decltype(glExtra.uniform4f)>(lookup("glUniform4f"));
  glExtra.texSubImage2D = reinterpret_cast<decltype(glExtra.texSubImage2D)>(lookup("glTexSubImage2D"));
  glExtra.genFramebuffers = reinterpret_cast<decltype(glExtra.genFramebuffers)>(lookup("glGenFramebuffers"));
  glExtra.deleteFramebuffers =
      reinterpret_cast<decltype(glExtra.deleteFramebuffers)>(lookup("glDeleteFramebuffers"));
  glExtra.bindFramebuffer = reinterpret_cast<decltype(glExtra.bindFramebuffer)>(lookup("glBindFramebuffer"));
  glExtra.framebufferTexture2D =
      reinterpret_cast<decltype(glExtra.framebufferTexture2D)>(lookup("glFramebufferTexture2D"));
  glExtra.checkFramebufferStatus =
      reinterpret_cast<decltype(glExtra.checkFramebufferStatus)>(lookup("glCheckFramebufferStatus"));
  if (!glExtra.drawArrays || !glExtra.finish || !glExtra.uniform4f || !glExtra.texSubImage2D ||
      !glExtra.genFramebuffers || !glExtra.deleteFramebuffers || !glExtra.bindFramebuffer ||
      !glExtra.framebufferTexture2D || !glExtra.checkFramebufferStatus) {
    error =
        "OpenGL functions glDrawArrays/glFinish/glUniform4f/glTexSubImage2D/framebuffer objects are not "
        "available";
    return false;
  }
  if (status != GL3W_OK || !imgl3wIsSupported(3, 3)) {
    error = "an OpenGL 3.3 core context is needed";
    return false;
  }
  return true;
}

}  // namespace corridor::ui
