#pragma once
// The two frame loops over one ViewerApp: a real GLFW window, and an OSMesa offscreen run on a
// virtual clock (each frame advances 1/fps seconds, rendering waits for every frame) whose result is
// deterministic. Both replay an optional event script through the same input path.
#include <string>
#include <vector>

#include "io/png_image.h"
#include "ui/input_events.h"
#include "ui/viewer_app.h"

namespace corridor::ui {

struct RunOptions {
  int windowWidth = 1024, windowHeight = 768;
  std::vector<ScriptedEvent> script;  // window: times count from the first image of the scan on screen
  double seconds = 0;                 // window: 0 = until closed; offscreen: 0 = until the script ends
  std::string grabPath;               // PNG of the composed window at the end
  bool grabWithPanel = true;
  double offscreenFps = 30;  // virtual frame rate of offscreen runs
  bool settle = true;        // offscreen: keep drawing (no input) until the image stops changing
  double maxUiFps = 120;     // window: frame pacing so the UI loop leaves the render threads CPU
};

// Composed window frame (rows top-down, alpha 255). Throws std::runtime_error on GL/OSMesa failure.
Rgba8Image runOffscreen(ViewerApp& app, const RunOptions& options);
// Returns when the window closes or options.seconds pass. Throws when no window can be opened.
void runWindow(ViewerApp& app, const RunOptions& options);

}  // namespace corridor::ui
