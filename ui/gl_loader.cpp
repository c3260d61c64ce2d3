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
  glExtra.texSubImage2D = reinterpret_cast<decltype(glExtra.texSubImage2D)>(lookup("glTexSubImage2D"));
  if (!glExtra.drawArrays || !glExtra.finish || !glExtra.texSubImage2D) {
    error = "OpenGL functions glDrawArrays/glFinish/glTexSubImage2D are not available";
    return false;
  }
  if (status != GL3W_OK || !imgl3wIsSupported(3, 3)) {
    error = "an OpenGL 3.3 core context is needed";
    return false;
  }
  return true;
}

}  // namespace corridor::ui
