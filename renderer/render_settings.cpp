#include "renderer/render_settings.h"

namespace corridor {

const char* toString(RenderMode mode) {
  switch (mode) {
    case RenderMode::Basic:
      return "basic";
    case RenderMode::Exact:
      return "exact";
    case RenderMode::Preview:
      return "preview";
    case RenderMode::Oracle:
      return "oracle";
  }
  return "?";
}

bool parseRenderMode(const std::string& text, RenderMode& mode) {
  for (RenderMode m : {RenderMode::Basic, RenderMode::Exact, RenderMode::Preview, RenderMode::Oracle})
    if (text == toString(m)) {
      mode = m;
      return true;
    }
  return false;
}

}  // namespace corridor
