#pragma once
// The viewer's autopilot is the scene module's centerline follower (io/scene/centerline_follower.h):
// the same flight drives `corridor flythrough`, `bench` and `coverage`, also where no viewer is built.
#include "io/scene/centerline_follower.h"
#include "ui/fly_camera.h"

namespace corridor::ui {

using corridor::CenterlinePath;
using AutopilotSettings = FollowerSettings;
using Autopilot = CenterlineFollower;

}  // namespace corridor::ui
