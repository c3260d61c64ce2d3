#pragma once
// Keeps the camera in the lumen: a position is free when the cells around it are space under the
// current transfer function (renderer.cells()), so the camera never flies into the wall it sees.
#include <glm/vec3.hpp>
#include <memory>

#include "renderer/cell_grid.h"
#include "renderer/volume.h"

namespace corridor::ui {

class LumenGuard {
 public:
  LumenGuard() = default;  // no grid: every move is allowed
  // clearanceMm: the camera keeps at least about this distance from non-space cells.
  LumenGuard(std::shared_ptr<const Volume> volume, std::shared_ptr<const CellGrid> cells,
             double clearanceMm = 1.0);

  bool active() const { return cells_ != nullptr; }
  // True when the point is inside the volume and the cells at it and clearanceMm along each axis are space.
  bool isFree(const glm::dvec3& world) const;
  // Where a move from `from` toward `to` ends: the full move when its path is free, otherwise slid
  // along the wall (axis components tried one at a time) or stopped. A camera that starts in a wall
  // (not free) may move freely so it can get out.
  glm::dvec3 move(const glm::dvec3& from, const glm::dvec3& to) const;

 private:
  bool cellIsSpace(const glm::dvec3& world) const;
  bool pathFree(const glm::dvec3& from, const glm::dvec3& to) const;
  std::shared_ptr<const Volume> volume_;
  std::shared_ptr<const CellGrid> cells_;
  double clearanceMm_ = 1.0;
};

}  // namespace corridor::ui
