#pragma once
// The camera's rates of change between flight requests (FrameRequest::positionPerS, forwardPerS,
// upPerS, cameraAtS), from which the render worker predicts the next flight picture's camera.
#include <glm/vec3.hpp>
#include <optional>

#include "renderer/camera.h"
#include "ui/render_worker.h"

namespace corridor::ui {

class FlightRates {
 public:
  // Sets request's rates from the last flight request's camera, measured at atS (steadyNowS): from
  // requests at least 5 ms apart (closer ones would make a noisy quotient), else the last rates. A
  // request that is not a flight's forgets the flight (zero rates).
  void stamp(FrameRequest& request, double atS);

 private:
  std::optional<Camera> lastCamera_;
  double lastCameraAtS_ = 0;
  glm::dvec3 positionPerS_{0.0}, forwardPerS_{0.0}, upPerS_{0.0};
};

}  // namespace corridor::ui
