#pragma once
// A free-flying camera pose in world mm: position and an orthonormal (right, up, forward) frame that
// mouse look, roll and keyboard flight rotate and move. No input or time handling here.
#include <glm/vec3.hpp>

#include "renderer/camera.h"

namespace corridor::ui {

// The fly camera's pose: forward and up are kept unit and orthogonal.
using Pose = CameraPose;

class FlyCamera {
 public:
  // forward and up need not be unit or orthogonal; up is re-orthogonalised (falls back to any
  // perpendicular when parallel to forward).
  void setPose(const glm::dvec3& position, const glm::dvec3& forward, const glm::dvec3& up);
  void setPose(const Pose& pose) { setPose(pose.position, pose.forward, pose.up); }
  const Pose& pose() const { return pose_; }
  void setPosition(const glm::dvec3& position) { pose_.position = position; }

  // Radians. Yaw turns about the camera's up (positive turns right), pitch about its right
  // (positive looks up), roll about forward (positive rolls clockwise as seen by the viewer).
  void yaw(double radians);
  void pitch(double radians);
  void roll(double radians);
  // Camera-local offset (x right, y up, z forward), mm, as a world vector.
  glm::dvec3 toWorld(const glm::dvec3& local) const;

  // The renderer's camera: this pose seen through `lens`.
  Camera toCamera(const Lens& lens) const { return Camera(pose_, lens); }

 private:
  void reorthonormalise();
  Pose pose_;
};

}  // namespace corridor::ui
