#include "ui/auto_mode.h"

namespace corridor::ui {

const char* toString(ViewMode mode) {
  for (const ViewModeName& m : kViewModes)
    if (m.mode == mode) return m.label;
  return "?";
}

const char* wordOf(ViewMode mode) {
  for (const ViewModeName& m : kViewModes)
    if (m.mode == mode) return m.word;
  return "?";
}

std::optional<ViewMode> viewModeNamed(const std::string& word) {
  for (const ViewModeName& m : kViewModes)
    if (word == m.word) return m.mode;
  return std::nullopt;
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
