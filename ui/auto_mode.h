#pragma once
// The viewer's render-mode choice and Auto mode's timing: preview while the camera moves, exact once
// it has been still for a delay. Time comes from the caller (seconds on any clock), so tests inject it.
#include <optional>
#include <string>

#include "renderer/render_settings.h"

namespace corridor::ui {

enum class ViewMode { Auto, Preview, Exact, Basic };

// The one table of the viewer's render modes, in ViewMode's order (the panel's list is indexed by it):
// the word the command line (--mode) and the session file (view.render_mode) use, and the name the
// panel and the on-screen label show.
struct ViewModeName {
  ViewMode mode;
  const char* word;   // "auto"
  const char* label;  // "Auto"
};
inline constexpr ViewModeName kViewModes[] = {{ViewMode::Auto, "auto", "Auto"},
                                              {ViewMode::Preview, "preview", "Preview"},
                                              {ViewMode::Exact, "exact", "Exact"},
                                              {ViewMode::Basic, "basic", "Basic"}};
const char* toString(ViewMode mode);  // the label
const char* wordOf(ViewMode mode);
// The mode a word names; none for any other text.
std::optional<ViewMode> viewModeNamed(const std::string& word);

class AutoModeSwitch {
 public:
  // Stillness before Auto asks for an exact frame: the viewer's one default (ViewerConfig::autoDelayS
  // and `corridor view --delay-ms` start from it).
  double delayS = 0.020;

  // The camera (or anything that changes the image) changed at nowS.
  void noteChange(double nowS) { lastChangeS_ = nowS; }
  // Whether anything can change the image without a new input event: the autopilot flies, a key or
  // mouse button is held, input is queued. When nothing can, the wait is pointless (the camera has
  // stopped for good): the still is due at once. The delay only bridges the gaps between events of
  // a motion that goes on (a drag, held keys). True until told otherwise.
  void setMotionPossible(bool possible) { motionPossible_ = possible; }
  // The renderer mode to request at nowS.
  RenderMode modeFor(ViewMode mode, double nowS) const;
  // The mode of the still, once the camera has been still for the delay.
  static RenderMode stillMode(ViewMode mode);
  bool stillEnough(double nowS) const { return !motionPossible_ || nowS - lastChangeS_ >= delayS; }
  double lastChangeS() const { return lastChangeS_; }

 private:
  double lastChangeS_ = -1e30;
  bool motionPossible_ = true;
};

}  // namespace corridor::ui
