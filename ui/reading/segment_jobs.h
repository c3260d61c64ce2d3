#pragma once
// The gas segments of the scan on screen, found off the UI thread: the list (once per scan) and one
// job at a time that computes a listed segment's centerline or seeds the gas region at a clicked
// voxel. The reader's choice comes out as a PathChange for the viewer's autopilot; the scan's own
// path is kept for the panel's "Whole colon" entry. The UI thread never waits for a search, except to
// cancel one or when `synchronous` (headless runs stay deterministic). Outcomes, one line each, go to
// the message string given at construction.
#include <atomic>
#include <future>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "io/lumen/colon_path.h"
#include "io/lumen/gas_segments.h"
#include "ui/viewer_scene.h"

namespace corridor::ui {

// A centerline for the autopilot: a gas segment picked in the list, seeded on a slice, or restored.
struct PathChange {
  std::vector<glm::dvec3> path;  // world mm, start to end
  bool fly = true;               // place the camera at its start and play; false: keep the camera
  std::string label;             // "segment 2 (64.1 ml, 110 mm)"
  std::vector<PathGap> gaps;     // arc ranges jumped (the whole-colon path's); none for a segment
  bool wholeColon = false;       // the scan's whole-colon path (back from a segment)
};

// One entry of the segment list: a segment of the scan's list or one seeded by a click.
struct SegmentEntry {
  GasSegment segment;
  bool seeded = false;                           // seeded by a click, not in the automatic list
  std::shared_ptr<const Centerline> centerline;  // once computed
};

class SegmentJobs {
 public:
  // `message` outlives this object; each outcome replaces it.
  SegmentJobs(bool synchronous, std::string& message);
  ~SegmentJobs();  // cancels the searches and waits for them
  SegmentJobs(const SegmentJobs&) = delete;
  SegmentJobs& operator=(const SegmentJobs&) = delete;

  void cancel() { stopAll(); }  // cancels the searches and waits for them
  // A new scan: the old one's work is cancelled and its list, choice and paths forgotten.
  void forgetScan(std::shared_ptr<const Volume> volume);
  // The same scan as another volume (cleansed or unsubtracted): later jobs read it.
  void setVolume(std::shared_ptr<const Volume> volume) { volume_ = std::move(volume); }
  // After forgetScan: lists the scan's segments in the background (when `list`), then seeds the
  // restored segment (restoreSegment) once no list is being made.
  void start(bool list);
  // A session's chosen segment: seeded (without flying) by startPendingRestore.
  void restoreSegment(const glm::ivec3& voxel) { restoreVoxel_ = voxel; }
  void startPendingRestore();
  // Every UI frame: adopts finished work, notes the scene's own path, and keeps a chosen segment's
  // path in place when the scan's automatic centerline arrives later.
  void follow(const ViewerScene& scene);

  void flySegment(size_t index);
  void seedSegment(const glm::ivec3& voxel);  // tissue and voxels outside the scan refused in the message
  void flyScanCenterline();
  std::optional<PathChange> takePathChange();
  bool pathChangePending() const { return pathChange_.has_value(); }

  const std::vector<glm::dvec3>& scanCenterline() const { return scanCenterline_; }
  const std::vector<SegmentEntry>& segments() const { return segments_; }
  int activeSegment() const { return activeSegment_; }  // -1: the scan's centerline
  bool running() const { return search_.valid() || job_.valid(); }
  bool searching() const { return search_.valid(); }
  std::string label(size_t index) const;  // "Segment 2: 64.1 ml, 110 mm (seeded)"

 private:
  struct JobResult {
    bool fly = true;
    std::optional<SeededSegment> seeded;           // the region clicked, or the entry picked
    std::shared_ptr<const Centerline> centerline;  // of a pick
    std::string error;                             // one line
  };
  void poll();
  void stopJob();
  void stopAll();
  void startSeedJob(const glm::ivec3& voxel, bool fly);

  bool synchronous_;
  std::string& message_;
  std::shared_ptr<const Volume> volume_;
  std::vector<SegmentEntry> segments_;
  int activeSegment_ = -1;
  std::future<std::vector<GasSegment>> search_;
  std::future<JobResult> job_;
  std::shared_ptr<std::atomic<bool>> searchCancel_, jobCancel_;
  std::optional<glm::ivec3> restoreVoxel_;
  std::optional<PathChange> pathChange_;
  std::vector<glm::dvec3> scanCenterline_;
  std::vector<PathGap> scanCenterlineGaps_;
  bool scanCenterlineWholeColon_ = false;
};

}  // namespace corridor::ui
