#pragma once
// Pinhole or parallel camera in world mm, and the image-plane mapping the renderer and the corridor
// footprints share.
#include <cmath>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace corridor {

enum class Projection { Perspective, Parallel };

// Where the camera is and where it looks, in world mm.
struct CameraPose {
  glm::dvec3 position{0.0};     // world mm; for parallel, the centre of the image plane
  glm::dvec3 forward{0, 0, 1};  // viewing direction (need not be normalised)
  glm::dvec3 up{0, -1, 0};      // approximate up; orthogonalised against forward
  glm::dvec3 right() const;     // unit forward x up: the image's +x direction
  bool operator==(const CameraPose&) const = default;
};

// How the camera projects, independent of where it is: what a viewer keeps while the pose moves.
struct Lens {
  Projection projection = Projection::Perspective;
  double verticalFovDeg = 90.0;  // perspective only, in (0, 180)
  double viewWidthMm = 100.0;    // parallel only: image width in world mm
  bool operator==(const Lens&) const = default;
};

// A pose seen through a lens: what the renderer casts. The members of both are members of Camera
// (camera.position, camera.projection), and pose() / lens() give either part alone.
struct Camera : CameraPose, Lens {
  Camera() = default;
  Camera(const CameraPose& pose, const Lens& lens) : CameraPose(pose), Lens(lens) {}
  const CameraPose& pose() const { return *this; }
  CameraPose& pose() { return *this; }
  const Lens& lens() const { return *this; }
  Lens& lens() { return *this; }

  static Camera lookAt(const glm::dvec3& eye, const glm::dvec3& target, const glm::dvec3& up);
  bool operator==(const Camera&) const = default;
};

// Orthonormal camera frame for one image size. Pixel (px, py) has its centre at (px + 0.5, py + 0.5);
// py = 0 is the top row.
struct CameraFrame {
  glm::dvec3 eye, right, up, forward;  // orthonormal; up = right x forward
  Projection projection;
  int width = 0, height = 0;
  double tanHalfY = 1, tanHalfX = 1;          // perspective
  double halfWidthMm = 1, halfHeightMm = 1;   // parallel
  double ndcPerPixelX = 1, ndcPerPixelY = 1;  // 2 / width, 2 / height: ray() multiplies, once per pixel

  // Throws std::invalid_argument when the camera (position, forward, up, lens) or the frame built
  // from it is not finite: the renderer refuses such a camera instead of casting non-finite rays.
  CameraFrame(const Camera& camera, int width, int height);
  // World ray through an image point (pixel units); direction is unit length. Inline: the renderer
  // calls it once per pixel.
  void ray(double px, double py, glm::dvec3& origin, glm::dvec3& direction) const {
    const double nx = px * ndcPerPixelX - 1.0, ny = 1.0 - py * ndcPerPixelY;
    if (projection == Projection::Perspective) {
      const glm::dvec3 v = forward + (nx * tanHalfX) * right + (ny * tanHalfY) * up;
      origin = eye;
      direction = v / std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
    } else {
      origin = eye + (nx * halfWidthMm) * right + (ny * halfHeightMm) * up;
      direction = forward;
    }
  }
  // Image point of a world position; returns false when it lies on or behind the eye (perspective).
  bool project(const glm::dvec3& world, glm::dvec2& pixel) const;
  // Size in mm of one pixel at distance t along the ray through the image centre.
  double pixelSizeMmAt(double depthMm) const;
};

}  // namespace corridor
