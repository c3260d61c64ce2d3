#include "ui/flight_rates.h"

namespace corridor::ui {

void FlightRates::stamp(FrameRequest& request, double atS) {
  if (!request.moving) {
    lastCamera_.reset();
    positionPerS_ = forwardPerS_ = upPerS_ = glm::dvec3(0.0);
    return;
  }
  const Camera& c = request.camera;
  if (lastCamera_ && atS - lastCameraAtS_ >= 0.005) {
    const double dt = atS - lastCameraAtS_;
    positionPerS_ = (c.position - lastCamera_->position) / dt;
    forwardPerS_ = (c.forward - lastCamera_->forward) / dt;
    upPerS_ = (c.up - lastCamera_->up) / dt;
  }
  if (!lastCamera_ || atS - lastCameraAtS_ >= 0.005) {
    lastCamera_ = c;
    lastCameraAtS_ = atS;
  }
  request.positionPerS = positionPerS_;
  request.forwardPerS = forwardPerS_;
  request.upPerS = upPerS_;
  request.cameraAtS = atS;
}

}  // namespace corridor::ui
