#include "ui/reading/coverage_tracker.h"

#include <algorithm>
#include <array>
#include <chrono>

#include "renderer/camera.h"

namespace corridor::ui {
namespace {

constexpr std::array<uint8_t, 4> kUnseenTint{255, 40, 200, 110};

// The seen cells of both records (same grid), as one record in increasing cell order.
reading::CoverageRecord unionOf(const reading::CoverageRecord& a, const reading::CoverageRecord& b) {
  if (a.cellDims != b.cellDims) return a;
  std::vector<std::pair<uint64_t, uint64_t>> runs = a.seenRuns;
  runs.insert(runs.end(), b.seenRuns.begin(), b.seenRuns.end());
  std::sort(runs.begin(), runs.end());
  reading::CoverageRecord out;
  out.cellDims = a.cellDims;
  for (const auto& [first, count] : runs) {
    if (!out.seenRuns.empty() && first <= out.seenRuns.back().first + out.seenRuns.back().second) {
      auto& last = out.seenRuns.back();
      last.second = std::max(last.first + last.second, first + count) - last.first;
    } else {
      out.seenRuns.emplace_back(first, count);
    }
  }
  return out;
}

}  // namespace

CoverageTracker::~CoverageTracker() {
  if (build_.valid()) build_.wait();
}

void CoverageTracker::forgetScan(bool keepCarried) {
  if (build_.valid()) build_.wait();  // it reads the old volume
  build_ = {};
  coverage_.reset();
  tintStateAsOf_.clear();
  cells_ = nullptr;
  paths_.clear();
  if (!keepCarried) carried_.reset();
}

void CoverageTracker::update(const std::shared_ptr<const Volume>& volume,
                             const std::shared_ptr<const CellGrid>& cells,
                             const std::vector<glm::dvec3>& path) {
  if (build_.valid()) {
    if (synchronous_) build_.wait();
    if (build_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return;
    coverage_ = build_.get();
    // The seen cells carried over apply once there is a wall: a scan's first coverage, before its
    // path is in, has none, and a session's record restored onto it would be lost.
    if (carried_ && coverage_->wallCells() > 0) {
      coverage_->restore(*carried_);
      tintStateAsOf_.clear();
      carried_.reset();
    }
  }
  const bool newPath = !path.empty() && std::find(paths_.begin(), paths_.end(), path) == paths_.end();
  if (cells.get() == cells_ && !newPath) return;
  if (newPath) paths_.push_back(path);
  // Another path (the centerline arrived, or a segment is flown) joins its lumen to the coverage; new
  // cells of the same scan (another transfer function, the session's) give another wall. Either way
  // the wall seen so far stays seen where it is still wall.
  if (coverage_ && coverage_->seenCells() > 0)
    carried_ = carried_ ? unionOf(*carried_, coverage_->record()) : coverage_->record();
  cells_ = cells.get();
  coverage_.reset();
  tintStateAsOf_.clear();
  std::vector<glm::dvec3> seeds;
  for (const std::vector<glm::dvec3>& p : paths_) seeds.insert(seeds.end(), p.begin(), p.end());
  build_ = std::async(std::launch::async, [volume, cells, seeds = std::move(seeds)] {
    return std::make_unique<reading::WallCoverage>(*volume, *cells, seeds);
  });
  if (synchronous_) update(volume, cells, path);  // adopt it now
}

void CoverageTracker::frameShown(FinishedFrame& frame) {
  const CameraFrame cf(frame.request.camera, frame.image->width, frame.image->height);
  // The tint shows the wall that was unseen when the camera last started to move: a flight frame
  // and the still that follows it (the last of many frames of its view, with the progressive still)
  // both mark what this movement revealed, e.g. the far sides of folds when looking back.
  const bool moving = frame.request.moving;
  if (coverage_ && moving && !lastShownMoving_) tintStateAsOf_ = coverage_->seenState();
  lastShownMoving_ = moving;
  std::vector<uint8_t> unseen;
  if (tint_ && coverage_)
    unseen = tintStateAsOf_.empty() ? coverage_->unseenMask(cf, *frame.image)
                                    : coverage_->unseenMask(cf, *frame.image, tintStateAsOf_);
  if (coverage_) coverage_->addFrame(cf, *frame.image, reading::kCoveragePixelStride);
  if (!unseen.empty()) {
    auto tinted = std::make_shared<Image>(*frame.image);
    reading::applyTint(*tinted, unseen, kUnseenTint);
    frame.image = std::move(tinted);
  }
}

}  // namespace corridor::ui
