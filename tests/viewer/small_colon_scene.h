#pragma once
// The small synthetic colon (125x75x100 voxels: same anatomy as the default phantom at 1.4 x 1.4 x 2 mm)
// as a viewer scene with the camera at the start of its centerline, shared by the viewer tests.
#include <memory>

#include "io/scene/phantom_colon.h"
#include "ui/autopilot.h"
#include "ui/viewer_scene.h"

namespace corridor {

inline ui::ViewerScene makeSmallColonScene() {
  using namespace ui;
  ColonPhantomOptions o;
  o.dims = {125, 75, 100};
  ColonPhantom ph = makeColonPhantom(o);
  ViewerScene s;
  s.path = ph.centerline;
  s.volume = std::make_shared<Volume>(std::move(ph.volume));
  s.tf = TransferFunction::colonoscopyPreset();
  s.name = "test colon";
  Autopilot pilot{CenterlinePath(s.path)};
  Pose start = pilot.poseAt(0, 1, glm::dvec3(0, 0, 1));
  s.startCamera = Camera::lookAt(start.position, start.position + start.forward, start.up);
  return s;
}

}  // namespace corridor
