#include "ui/reading/segment_jobs.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <glm/vector_relational.hpp>

namespace corridor::ui {
namespace {

constexpr const char* kWholeColonLabel = "whole colon (the scan's centerline)";

}  // namespace

SegmentJobs::SegmentJobs(bool synchronous, std::string& message)
    : synchronous_(synchronous), message_(message) {}

SegmentJobs::~SegmentJobs() {
  stopAll();
}

std::string SegmentJobs::label(size_t index) const {
  const GasSegment& s = segments_[index].segment;
  char text[96];
  std::snprintf(text, sizeof text, "Segment %zu: %.1f ml, %.0f mm%s", index + 1, s.volumeMl, s.lengthMm,
                segments_[index].seeded ? " (seeded)" : "");
  return text;
}

void SegmentJobs::forgetScan(std::shared_ptr<const Volume> volume) {
  stopAll();
  volume_ = std::move(volume);
  segments_.clear();
  activeSegment_ = -1;
  pathChange_.reset();
  scanCenterline_.clear();
  scanCenterlineGaps_.clear();
}

void SegmentJobs::start(bool list) {
  if (list) {
    searchCancel_ = std::make_shared<std::atomic<bool>>(false);
    search_ = std::async(std::launch::async, [volume = volume_, cancel = searchCancel_] {
      GasSegmentOptions o;
      o.cancel = cancel.get();
      return findGasSegments(*volume, o);
    });
    if (synchronous_) poll();
  }
  startPendingRestore();
}

void SegmentJobs::startPendingRestore() {
  if (!restoreVoxel_ || search_.valid()) return;
  startSeedJob(*restoreVoxel_, false);
  restoreVoxel_.reset();
}

void SegmentJobs::stopJob() {
  if (!job_.valid()) return;
  jobCancel_->store(true);
  job_.wait();
  job_ = {};
}

void SegmentJobs::stopAll() {
  stopJob();
  if (search_.valid()) {
    searchCancel_->store(true);
    search_.wait();
    search_ = {};
  }
}

void SegmentJobs::follow(const ViewerScene& scene) {
  poll();
  // The scene's path is the scan's own unless a segment's stands in for it (or is about to).
  if (!pathChange_ && !scene.path.empty()) {
    const SegmentEntry* active = activeSegment_ >= 0 ? &segments_[size_t(activeSegment_)] : nullptr;
    if (!active || !active->centerline || scene.path != active->centerline->points)
      scanCenterline_ = scene.path, scanCenterlineGaps_ = scene.pathGaps,
      scanCenterlineWholeColon_ = scene.wholeColonPath;
  }
  // The scan's automatic centerline arriving (from the loader) after a segment was picked or restored
  // does not take the segment's place: the reader chose it. The camera stays where it is.
  if (activeSegment_ >= 0 && !pathChange_) {
    const SegmentEntry& active = segments_[size_t(activeSegment_)];
    if (active.centerline && scene.path != active.centerline->points)
      pathChange_ = PathChange{active.centerline->points, false, label(size_t(activeSegment_)), {}, false};
  }
}

void SegmentJobs::flyScanCenterline() {
  if (scanCenterline_.empty()) return;
  stopJob();  // a centerline still being computed would take the path back
  restoreVoxel_.reset();
  activeSegment_ = -1;
  pathChange_ =
      PathChange{scanCenterline_, true, kWholeColonLabel, scanCenterlineGaps_, scanCenterlineWholeColon_};
  message_ = std::string("Flying the ") + kWholeColonLabel;
}

void SegmentJobs::flySegment(size_t index) {
  if (index >= segments_.size() || !volume_) return;
  if (segments_[index].centerline) {
    activeSegment_ = int(index);
    pathChange_ = PathChange{segments_[index].centerline->points, true, label(index), {}, false};
    message_ = "Flying " + label(index);
    return;
  }
  stopJob();
  jobCancel_ = std::make_shared<std::atomic<bool>>(false);
  job_ = std::async(std::launch::async,
                    [volume = volume_, segment = segments_[index].segment, cancel = jobCancel_] {
                      JobResult r;
                      r.seeded = SeededSegment{SeededSegment::Outcome::Segment, 0.0, segment};
                      try {
                        GasSegmentOptions o;
                        o.cancel = cancel.get();
                        r.centerline = std::make_shared<Centerline>(segmentCenterline(*volume, segment, o));
                      } catch (const SearchCancelled&) {
                        r.error = "cancelled";
                      } catch (const std::exception& e) {
                        r.error = e.what();
                      }
                      return r;
                    });
  message_ = "Computing the centerline of " + label(index) + " ...";
  if (synchronous_) poll();
}

void SegmentJobs::seedSegment(const glm::ivec3& voxel) {
  if (!volume_) return;
  const GasSegmentOptions defaults;
  if (glm::any(glm::lessThan(voxel, glm::ivec3(0))) ||
      glm::any(glm::greaterThanEqual(voxel, volume_->dims))) {
    message_ = "Outside the scan: click gas inside it to seed a segment";
    return;
  }
  const int hu = volume_->at(voxel.x, voxel.y, voxel.z);
  if (!(hu < defaults.airBelowHu)) {  // said at once, without a search
    char text[160];
    std::snprintf(text, sizeof text, "Voxel %d, %d, %d is tissue (HU %d), not gas: no segment to seed there",
                  voxel.x, voxel.y, voxel.z, hu);
    message_ = text;
    return;
  }
  startSeedJob(voxel, true);
}

void SegmentJobs::startSeedJob(const glm::ivec3& voxel, bool fly) {
  stopJob();
  jobCancel_ = std::make_shared<std::atomic<bool>>(false);
  job_ = std::async(std::launch::async, [volume = volume_, cancel = jobCancel_, voxel, fly] {
    JobResult r;
    r.fly = fly;
    try {
      GasSegmentOptions o;
      o.cancel = cancel.get();
      o.centerlines = true;
      r.seeded = gasSegmentAt(*volume, voxel, o);
    } catch (const SearchCancelled&) {
      r.error = "cancelled";
    } catch (const std::exception& e) {
      r.error = e.what();
    }
    return r;
  });
  message_ = "Finding the gas region and its centerline ...";
  if (synchronous_) poll();
}

std::optional<PathChange> SegmentJobs::takePathChange() {
  std::optional<PathChange> change = std::move(pathChange_);
  pathChange_.reset();
  return change;
}

void SegmentJobs::poll() {
  auto ready = [this](auto& future) {
    if (!future.valid()) return false;
    if (synchronous_) future.wait();
    return future.wait_for(std::chrono::seconds(0)) == std::future_status::ready;
  };
  if (ready(search_)) {
    try {
      std::vector<SegmentEntry> listed;
      for (GasSegment& s : search_.get()) listed.push_back({std::move(s), false, nullptr});
      // Seeded while the list was being made: kept after it unless the list has them.
      for (SegmentEntry& e : segments_) {
        auto same = std::find_if(listed.begin(), listed.end(),
                                 [&](const SegmentEntry& l) { return l.segment.sameRegionAs(e.segment); });
        if (same != listed.end())
          same->centerline = e.centerline;
        else
          listed.push_back(std::move(e));
      }
      const std::optional<GasSegment> active =
          activeSegment_ >= 0 ? std::optional<GasSegment>(segments_[size_t(activeSegment_)].segment)
                              : std::nullopt;
      segments_ = std::move(listed);
      activeSegment_ = -1;
      for (size_t i = 0; active && i < segments_.size(); ++i)
        if (segments_[i].segment.sameRegionAs(*active)) activeSegment_ = int(i);
    } catch (const SearchCancelled&) {
    } catch (const std::exception& e) {
      message_ = std::string("Gas segments: ") + e.what();
    }
    search_ = {};
    startPendingRestore();
  }
  if (!ready(job_)) return;
  JobResult r = job_.get();
  job_ = {};
  if (r.error == "cancelled") return;
  if (!r.error.empty()) {
    message_ = "No centerline: " + r.error;
    return;
  }
  if (!r.seeded) return;
  switch (r.seeded->outcome) {
    case SeededSegment::Outcome::OutsideVolume:
      message_ = "Outside the scan: click gas inside it to seed a segment";
      return;
    case SeededSegment::Outcome::NotAir:
      message_ = "Tissue (HU " + std::to_string(int(r.seeded->hu)) + "), not gas: no segment to seed there";
      return;
    case SeededSegment::Outcome::OutsideBody:
      message_ = "That is the air around the body, not a gas segment";
      return;
    case SeededSegment::Outcome::Segment:
      break;
  }
  GasSegment& seeded = *r.seeded->segment;
  if (seeded.centerline) {
    r.centerline = std::make_shared<Centerline>(std::move(*seeded.centerline));
    seeded.centerline.reset();
  }
  if (!r.centerline) return;
  auto same = std::find_if(segments_.begin(), segments_.end(),
                           [&](const SegmentEntry& e) { return e.segment.sameRegionAs(seeded); });
  if (same == segments_.end()) {
    segments_.push_back({std::move(seeded), true, nullptr});
    same = segments_.end() - 1;
  }
  const size_t index = size_t(same - segments_.begin());
  segments_[index].centerline = r.centerline;
  activeSegment_ = int(index);
  pathChange_ = PathChange{r.centerline->points, r.fly, label(index), {}, false};
  message_ = (r.fly ? "Flying " : "Restored ") + label(index);
}

}  // namespace corridor::ui
