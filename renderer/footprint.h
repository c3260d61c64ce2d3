#pragma once
// Projected cell outlines on the image plane (pixel units) and their pixel coverage. A pixel is
// covered when its centre (px + 0.5, py + 0.5) lies inside the convex outline, edges included.
#include <glm/vec2.hpp>
#include <vector>

#include "renderer/camera.h"

namespace corridor {

struct PixelRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // half-open [x0, x1) x [y0, y1)
};

// Convex polygon, counter-clockwise in image coordinates, at most 8 vertices.
struct ConvexOutline {
  glm::dvec2 v[8];
  int count = 0;
};

// Convex hull of up to 8 points (Andrew's monotone chain); collinear points dropped.
ConvexOutline convexHull(const glm::dvec2* points, int n);

// Calls visit(px, py) for each covered pixel inside clip, row by row. `grow` widens the outline by
// that many pixels (used to make perspective footprints conservative against rounding).
template <class Visit>
void rasterizeOutline(const ConvexOutline& outline, const PixelRect& clip, double grow, Visit&& visit);

// The cell's 8 corners in world mm, for a cell with lower voxel corner `cell`.
void cellCornersWorld(const glm::dvec3& origin, const glm::dvec3& spacing, const glm::ivec3& cell,
                      glm::dvec3 corners[8]);

// Parallel projection: every cell's outline is the same up to translation, so one template per view
// holds the outline relative to the projection of the cell's corner 0.
struct FootprintTemplate {
  ConvexOutline outline;  // relative to corner 0's image point
  bool valid = false;
  void build(const CameraFrame& frame, const glm::dvec3& spacing);
  ConvexOutline placedAt(const glm::dvec2& corner0) const {
    ConvexOutline o = outline;
    for (int i = 0; i < o.count; ++i) o.v[i] += corner0;
    return o;
  }
};

// Perspective: projects a cell's 8 corners and returns their hull. Corner camera coordinates are the
// grid origin's plus whole multiples of the three voxel steps, so a cell costs 8 divisions, not 8 full
// projections. project() returns false if a corner is at or behind the eye (no finite footprint).
class CellProjector {
 public:
  CellProjector(const CameraFrame& frame, const glm::dvec3& gridOrigin, const glm::dvec3& spacing);
  bool project(const glm::ivec3& cell, ConvexOutline& out) const { return projectBlock(cell, 1, out); }
  // The box of cells [lo, lo + edge) per axis, projected the same way.
  bool projectBlock(const glm::ivec3& lo, int edge, ConvexOutline& out) const;

 private:
  glm::dvec3 origin_;         // camera coordinates (right, up, forward) of voxel (0,0,0), mm
  glm::dvec3 step_[3];        // camera coordinates of one voxel step along x, y, z
  double sx_, sy_, cx_, cy_;  // pixel = (c + s * x / z) per axis
};

}  // namespace corridor

#include "renderer/footprint_inl.h"
