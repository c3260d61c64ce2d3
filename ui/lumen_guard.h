#pragma once
// Keeps the camera in the lumen: a position is free when the cells around it are space under the
// current transfer function (renderer.cells()), so the camera never flies into the wall it sees.
// The clearance is in world mm, not voxels: about 2.5 mm keeps a wall the camera flies up to at a
// distance where it is still seen as a surface (at one voxel, 0.7 mm, it fills the view).
#include <glm/vec3.hpp>
#include <memory>

#include "renderer/cell_grid.h"
#include "renderer/volume.h"

namespace corridor::ui {

class LumenGuard {
 public:
  LumenGuard() = default;  // no grid: every move is allowed
  static constexpr double kDefaultClearanceMm = 2.5;
  // clearanceMm: the camera keeps at least about this distance (world mm) from non-space cells.
  LumenGuard(std::shared_ptr<const Volume> volume, std::shared_ptr<const CellGrid> cells,
             double clearanceMm = kDefaultClearanceMm);

  bool active() const { return cells_ != nullptr; }
  double clearanceMm() const { return clearanceMm_; }
  // True when the point is inside the volume and the cells at it, clearanceMm along each axis and
  // clearanceMm along each diagonal are space.
  bool isFree(const glm::dvec3& world) const;
  // Where a move from `from` toward `to` ends: the full move when its path is free, otherwise slid
  // along the wall (axis components tried one at a time, each taken as far as it stays free). A camera closer
  // to the wall than the clearance (a bronchus narrower than it) still moves through space cells but not into
  // the wall; one that starts inside the wall moves freely so it can get out.
  glm::dvec3 move(const glm::dvec3& from, const glm::dvec3& to) const;

 private:
  bool cellIsSpace(const glm::dvec3& world) const;
  bool isFreeWithin(const glm::dvec3& world, double clearanceMm) const;
  bool pathFree(const glm::dvec3& from, const glm::dvec3& to, double clearanceMm) const;
  std::shared_ptr<const Volume> volume_;
  std::shared_ptr<const CellGrid> cells_;
  double clearanceMm_ = kDefaultClearanceMm;
};

}  // namespace corridor::ui
