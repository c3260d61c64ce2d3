#include "ui/auto_mode.h"

namespace corridor::ui {

const char* toString(ViewMode mode) {
  switch (mode) {
    case ViewMode::Auto:
      return "Auto";
    case ViewMode::Preview:
      return "Preview";
    case ViewMode::Exact:
      return "Exact";
    case ViewMode::Basic:
      return "Basic";
  }
  return "?";
}

RenderMode AutoModeSwitch::stillMode(ViewMode mode) {
  return mode == ViewMode::Auto ? RenderMode::Exact : AutoModeSwitch().modeFor(mode, 0.0);
}

RenderMode AutoModeSwitch::modeFor(ViewMode mode, double nowS) const {
  switch (mode) {
    case ViewMode::Auto:
      return stillEnough(nowS) ? RenderMode::Exact : RenderMode::Preview;
    case ViewMode::Preview:
      return RenderMode::Preview;
    case ViewMode::Exact:
      return RenderMode::Exact;
    case ViewMode::Basic:
      return RenderMode::Basic;
  }
  return RenderMode::Preview;
}

}  // namespace corridor::ui
