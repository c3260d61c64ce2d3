#pragma once
// The viewer's wall coverage of the scan on screen: built off the UI thread for the renderer's cells
// and every path flown on the scan (a full-size scan takes a few hundred ms), fed with each frame
// shown, and tinting the wall not yet seen. Seen cells carried over (a session's record, or the
// coverage's before its lumen grew) are applied once the new coverage has a wall.
#include <future>
#include <memory>
#include <optional>
#include <vector>

#include "renderer/cell_grid.h"
#include "renderer/volume.h"
#include "ui/reading/reading_session.h"
#include "ui/reading/wall_coverage.h"
#include "ui/render_worker.h"

namespace corridor::ui {

class CoverageTracker {
 public:
  explicit CoverageTracker(bool synchronous) : synchronous_(synchronous) {}
  ~CoverageTracker();  // waits for a build still running
  CoverageTracker(const CoverageTracker&) = delete;
  CoverageTracker& operator=(const CoverageTracker&) = delete;

  // A new scan: the old coverage and its paths go; a record given by carryOver() before stays only
  // when `keepCarried` (the session's own scan).
  void forgetScan(bool keepCarried);
  // Every UI frame: adopts a finished build; starts another when the cells changed or `path` (world
  // mm, the scene's) was not flown before. Synchronous: waits for it.
  void update(const std::shared_ptr<const Volume>& volume, const std::shared_ptr<const CellGrid>& cells,
              const std::vector<glm::dvec3>& path);
  // A frame reached the screen: its first hits count as seen; with the tint on, `frame.image` is
  // replaced by a copy with the wall no earlier frame had seen tinted.
  void frameShown(FinishedFrame& frame);
  // Seen cells to apply to the coverage (a restored session's), or none.
  void carryOver(const reading::CoverageRecord& record) { carried_ = record; }
  void dropCarried() { carried_.reset(); }

  const reading::WallCoverage* coverage() const { return coverage_.get(); }
  bool tint() const { return tint_; }
  bool& tintFlag() { return tint_; }  // the panel's checkbox
  void setTint(bool on) { tint_ = on; }

 private:
  bool synchronous_;
  bool tint_ = false;
  std::unique_ptr<reading::WallCoverage> coverage_;
  const CellGrid* cells_ = nullptr;
  std::future<std::unique_ptr<reading::WallCoverage>> build_;
  std::optional<reading::CoverageRecord> carried_;
  // Every path the viewer has flown on this scan (its centerline, each segment's): the coverage's
  // lumen is the space connected to any of them, so flying another segment adds its wall to the count.
  std::vector<std::vector<glm::dvec3>> paths_;
  bool lastShownMoving_ = false;
  std::vector<uint8_t> tintStateAsOf_;  // the seen state when the camera last started moving
};

}  // namespace corridor::ui
