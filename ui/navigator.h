#pragma once
// Turns held keys, mouse drags and scrolling into flight of a FlyCamera: W/S or Up/Down forward and
// back, A/D (Left/Right) strafe, R/F up and down, Q/E roll, Shift faster; drag looks around, scroll
// changes the speed. Motion is in mm per second of the dt passed in, so it does not depend on frame rate.
#include <array>

#include "ui/fly_camera.h"
#include "ui/lumen_guard.h"

namespace corridor::ui {

struct FlightSettings {
  double speedMmPerS = 20.0;
  double fastFactor = 4.0;         // with Shift held
  double lookRadPerPixel = 0.005;  // mouse drag
  double rollRadPerS = 1.2;
  double scrollSpeedFactor = 1.25;  // per scroll notch
  double minSpeedMmPerS = 1.0, maxSpeedMmPerS = 200.0;
};

class Navigator {
 public:
  FlightSettings settings;

  void keyDown(int key);
  void keyUp(int key);
  void releaseAll();  // e.g. when ImGui takes the keyboard or the window loses focus
  void mouseDown(int button, double x, double y);
  void mouseUp(int button);
  void mouseMove(double x, double y);
  void scroll(double notches);

  // Applies the keys held for dt seconds and the mouse look gathered since the last call, keeping the
  // camera in the lumen. Returns true when the pose changed.
  bool update(double dt, FlyCamera& camera, const LumenGuard& guard);
  // A flight key is held or the mouse is dragging (the user is steering).
  bool steering() const;
  bool held(int key) const { return key >= 0 && key < int(held_.size()) && held_[size_t(key)]; }

 private:
  std::array<bool, 512> held_{};
  bool dragging_ = false;
  double lastX_ = 0, lastY_ = 0;
  double pendingYawPx_ = 0, pendingPitchPx_ = 0;
};

}  // namespace corridor::ui
