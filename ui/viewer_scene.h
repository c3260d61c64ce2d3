#pragma once
// What the viewer shows is the one opener's Scene (io/scene/scene_source.h): a volume, its path and
// transfer function, and where the camera starts. In the viewer `volume` is the one on screen: U swaps
// it between the cleansed copy and the scan as read (`unsubtracted`).
#include "io/scene/scene_source.h"

namespace corridor::ui {

using ViewerScene = corridor::Scene;

}  // namespace corridor::ui
