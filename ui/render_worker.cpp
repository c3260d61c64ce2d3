#include "ui/render_worker.h"

#include <pthread.h>

#include <algorithm>
#include <chrono>
#include <glm/geometric.hpp>

#include "renderer/refined_frame.h"
#include "renderer/renderer.h"
#include "renderer/reprojection.h"
#include "ui/thread_cpu.h"

namespace corridor::ui {

double steadyNowS() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

bool FrameRequest::sameImageAs(const FrameRequest& other) const {
  return camera == other.camera && settings == other.settings && tf == other.tf &&
         refineThreshold == other.refineThreshold && reuseMaxAge == other.reuseMaxAge;
}

void applyFlightChoice(FrameRequest& request, const FlightChoice& choice,
                       const FrameBudgetSettings& settings) {
  request.measureError = settings.methods.size() > 1;
  if (request.settings.mode != RenderMode::Preview) return;
  request.refineThreshold =
      choice.method == FlightMethod::Refined ? std::max(1, settings.refineThreshold) : 0;
  request.reuseMaxAge = choice.method == FlightMethod::Reprojected ? std::max(1, settings.reuseMaxAge) : 0;
}

FlightMeasure flightMeasure(const FinishedFrame& frame) {
  FlightMeasure m;
  const FrameRequest& r = frame.request;
  m.method = r.reuseMaxAge > 0 ? FlightMethod::Reprojected
                               : (r.refineThreshold > 0 ? FlightMethod::Refined : FlightMethod::Full);
  m.scale = r.scale;
  m.renderMs = frame.stats.ms;
  m.methodMse = m.method == FlightMethod::Full ? 0.0 : frame.methodMse;
  m.halfScaleMse = frame.halfScaleMse;
  return m;
}

FrameRequest predictedFlightFrame(const FrameRequest& request, double atS, double maxAheadS) {
  FrameRequest out = request;
  const double ahead = std::clamp(atS - request.cameraAtS, 0.0, std::max(0.0, maxAheadS));
  const bool moves = request.positionPerS != glm::dvec3(0.0) || request.forwardPerS != glm::dvec3(0.0) ||
                     request.upPerS != glm::dvec3(0.0);
  if (!moves || ahead <= 0) return out;
  Camera& c = out.camera;
  const glm::dvec3 forward = c.forward + request.forwardPerS * ahead;
  const glm::dvec3 up = c.up + request.upPerS * ahead;
  if (glm::length(forward) < 1e-9) return out;
  c.position += request.positionPerS * ahead;
  c.forward = glm::normalize(forward);
  const glm::dvec3 upOrtho = up - glm::dot(up, c.forward) * c.forward;
  if (glm::length(upOrtho) > 1e-9) c.up = glm::normalize(upOrtho);
  out.cameraAtS = request.cameraAtS + ahead;
  return out;
}

struct RenderWorker::RendererBox {
  Renderer renderer;
  ReprojectionHistory history;  // the last reprojected (or reprojection-ready) flight picture
  int refineChecks = 0;         // pictures refined so far: the phase of their checked tiles
};

RenderWorker::RenderWorker(std::shared_ptr<const Volume> volume, const TransferFunction& tf,
                           bool deferGradients)
    : volume_(std::move(volume)), box_(std::make_unique<RendererBox>()) {
  box_->renderer.setVolume(volume_);
  box_->renderer.setTransferFunction(tf);
  box_->renderer.prepare(0, /*shading=*/!deferGradients);  // classification (and gradients) off the UI path
  gradientsReady_ = !deferGradients;
  cells_ = std::make_shared<CellGrid>(box_->renderer.cells());
  thread_ = std::thread([this] { run(); });
}

RenderWorker::~RenderWorker() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
    cancel_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void RenderWorker::submit(const FrameRequest& request) {
  std::lock_guard lock(mutex_);
  lastSubmitted_ = request;
  if (pending_ && pending_->sameImageAs(request)) return;
  if (!pending_ && inProgress_ && inProgress_->sameImageAs(request)) return;
  if (!pending_ && !inProgress_ && latest_.image && latest_.request.sameImageAs(request)) {
    // A flight frame that happened to be at the still's size is that still: publish it as such.
    if (latest_.request.moving && !request.moving) {
      latest_.request = request;
      ++latest_.serial;
    }
    return;
  }
  // A preview in progress is finished when another preview follows (so flying keeps showing images);
  // anything else no longer wanted is cancelled: an exact frame after a move, or the preview in the
  // way of the exact frame once the camera stops.
  // A flight frame in progress also finishes when nothing is on screen yet: the first picture of a
  // scene comes from the quick reduced frame, not from the full-resolution still behind it.
  bool keepMoving = inProgress_ && inProgress_->moving && (request.moving || !latest_.image);
  if (inProgress_ && !inProgress_->sameImageAs(request) && !keepMoving) cancel_ = true;
  pending_ = request;
  pendingSinceS_ = steadyNowS();
  wake_.notify_all();
}

FinishedFrame RenderWorker::latest() const {
  std::lock_guard lock(mutex_);
  takenSerial_ = latest_.serial;
  return latest_;
}

WorkerProgress RenderWorker::progress() const {
  std::lock_guard lock(mutex_);
  WorkerProgress p;
  p.busy = inProgress_.has_value();
  if (inProgress_) p.mode = inProgress_->settings.mode;
  p.tilesDone = tilesDone_;
  p.tilesTotal = tilesTotal_;
  return p;
}

void RenderWorker::waitIdle() {
  std::unique_lock lock(mutex_);
  idle_.wait(lock, [this] { return !pending_ && !inProgress_; });
}

void RenderWorker::setOnChange(std::function<void()> onChange) {
  std::lock_guard lock(mutex_);
  onChange_ = std::move(onChange);
}

bool RenderWorker::collectTiles(TileUpdate& update) {
  std::lock_guard lock(mutex_);
  if (sheet_.frameId == 0) return false;
  bool newFrame = update.frameId != sheet_.frameId;
  size_t before = update.tiles.size();
  if (newFrame) {
    update.tiles.clear();
    before = 0;
    update.frameId = sheet_.frameId;
    update.request = sheet_.request;
    update.width = sheet_.width;
    update.height = sheet_.height;
  }
  update.tilesDone = tilesDone_;
  update.tilesTotal = tilesTotal_;
  for (const TileRect& r : sheet_.fresh) {
    TileUpdate::Tile tile{r, {}};
    const size_t rowBytes = size_t(r.x1 - r.x0) * 4;
    tile.rgba.resize(rowBytes * size_t(r.y1 - r.y0));
    for (int y = r.y0; y < r.y1; ++y)
      std::copy_n(sheet_.rgba.data() + (size_t(y) * size_t(sheet_.width) + size_t(r.x0)) * 4, rowBytes,
                  tile.rgba.data() + size_t(y - r.y0) * rowBytes);
    update.tiles.push_back(std::move(tile));
  }
  sheet_.fresh.clear();
  return newFrame || update.tiles.size() > before;
}

std::shared_ptr<const CellGrid> RenderWorker::cells() const {
  std::lock_guard lock(mutex_);
  return cells_;
}

std::shared_ptr<Image> RenderWorker::imageFor(int width, int height) {
  // Only this list and the caller ever hold an image with use_count 1: nobody can take a new reference
  // to it meanwhile (the UI gets images only from latest_, which does not hold it).
  for (const std::shared_ptr<Image>& image : images_)
    if (image.use_count() == 1 && image->width == width && image->height == height) return image;
  if (images_.size() >= kSpareImages) {
    auto smallest = images_.end();
    for (auto it = images_.begin(); it != images_.end(); ++it)
      if (it->use_count() == 1 &&
          (smallest == images_.end() || (*it)->rgba.size() < (*smallest)->rgba.size()))
        smallest = it;
    if (smallest != images_.end()) images_.erase(smallest);
  }
  auto image = std::make_shared<Image>();
  if (images_.size() < kSpareImages) images_.push_back(image);
  return image;
}

void RenderWorker::run() {
  pthread_setname_np(pthread_self(), kRenderThreadName);  // for the report's per-thread CPU
  Renderer& renderer = box_->renderer;
  uint64_t classifiedFor = renderer.transferFunction().opacityHash();
  std::unique_lock lock(mutex_);
  double idleSinceS = steadyNowS();
  while (true) {
    wake_.wait(lock, [this] { return stop_ || pending_.has_value(); });
    if (stop_) return;
    const double startS = steadyNowS();
    const double idleBeforeMs = 1000.0 * (startS - idleSinceS);
    const double requestWaitMs = 1000.0 * std::max(0.0, startS - pendingSinceS_);
    FrameRequest request = std::move(*pending_);
    pending_.reset();
    inProgress_ = request;
    cancel_ = false;
    tilesDone_ = 0;
    tilesTotal_ = 0;
    std::function<void()> onChange = onChange_;
    if (request.progressive) {
      ++sheet_.frameId;
      sheet_.request = request;
      sheet_.width = request.settings.width;
      sheet_.height = request.settings.height;
      // Not cleared: only the rectangles of finished tiles are ever read, after they were copied in.
      sheet_.rgba.resize(size_t(sheet_.width) * size_t(sheet_.height) * 4);
      sheet_.fresh.clear();
    }
    lock.unlock();

    renderer.setTransferFunction(request.tf);
    std::shared_ptr<Image> image = imageFor(request.settings.width, request.settings.height);
    FrameStats stats;
    RenderControl control;
    control.cancel = &cancel_;
    control.onTile = [this](int done, int total) {
      // Threads report out of order: a slower thread's count must not take back a larger one.
      int seen = tilesDone_.load();
      while (done > seen && !tilesDone_.compare_exchange_weak(seen, done)) {
      }
      tilesTotal_ = total;
    };
    const int tileLimit = tileLimit_;
    std::atomic<int> tilesFinished{0};
    if (request.progressive) {
      Image* rendering = image.get();
      control.onTileDone = [this, rendering, tileLimit, &tilesFinished](const TileRect& r) {
        {
          // The renderer wrote this rectangle for the last time; copy it into the second buffer.
          std::lock_guard sheetLock(mutex_);
          const size_t rowBytes = size_t(r.x1 - r.x0) * 4;
          for (int y = r.y0; y < r.y1; ++y) {
            size_t at = (size_t(y) * size_t(rendering->width) + size_t(r.x0)) * 4;
            std::copy_n(rendering->rgba.data() + at, rowBytes, sheet_.rgba.data() + at);
          }
          sheet_.fresh.push_back(r);
        }
        if (tileLimit > 0 && ++tilesFinished >= tileLimit) cancel_ = true;
      };
    }
    RenderSettings settings = request.settings;
    const bool unshadedStandIn = settings.shading && !gradientsReady_;
    if (unshadedStandIn) settings.shading = false;
    const double cpuStartMs = callingThreadCpuMs();
    bool complete = false;
    double methodMse = -1, reusedShare = 0;
    if (request.moving && request.reuseMaxAge > 0 && settings.mode == RenderMode::Preview) {
      ReprojectionSettings reproject;
      reproject.maxAge = request.reuseMaxAge;
      reproject.refreshPeriod = request.reuseMaxAge;
      ReprojectionStats reprojected;
      complete = renderReprojected(renderer, request.camera, settings, reproject, box_->history, *image,
                                   reprojected, control);
      stats = reprojected.cast;
      stats.ms = reprojected.ms;
      reusedShare = reprojected.reusedShare();
      if (reprojected.full)
        methodMse = 0;
      else if (reprojected.checked > 0)
        methodMse = reprojected.measuredReuseMse() * reusedShare;
    } else if (request.moving && request.refineThreshold > 0 && settings.mode == RenderMode::Preview) {
      RefineSettings refine;
      refine.colourThreshold = request.refineThreshold;
      refine.checkEvery = 16;
      refine.checkPhase = box_->refineChecks++ % refine.checkEvery;
      RefinedFrameStats refined;
      complete = renderRefined(renderer, request.camera, settings, refine, *image, refined, control);
      stats = refined.coarse;
      stats.addCounters(refined.fine);
      stats.ms = refined.ms;
      const int left = refined.tilesTotal - refined.tilesRefined;
      if (refined.checkedPixels > 0 && refined.tilesTotal > 0)
        methodMse =
            refined.measuredInterpolationMse() * double(left - refined.tilesChecked) / refined.tilesTotal;
      else if (left == 0)
        methodMse = 0;
    } else {
      complete = renderer.render(request.camera, settings, *image, stats, nullptr, control);
    }
    const double workerCpuMs = callingThreadCpuMs() - cpuStartMs;
    if (complete && request.moving && request.reuseMaxAge == 0 && settings.mode == RenderMode::Preview &&
        box_->history.valid) {
      // Reprojection is in use: the next reprojected picture starts from this one (a refined one is
      // partly interpolated, not cast: none).
      if (request.refineThreshold == 0)
        keepAsHistory(request.camera, settings, renderer.transferFunction(), *image, box_->history);
      else
        box_->history.clear();
    }
    // The budget's upscaling measure, only for flight frames when it chooses among methods (a few ms at
    // most, every fourth row).
    const double halfMse = complete && request.moving && request.measureError ? halfScaleMse(*image) : -1;
    std::shared_ptr<const CellGrid> newCells;
    uint64_t hash = request.tf.opacityHash();
    if (hash != classifiedFor) {
      classifiedFor = hash;
      newCells = std::make_shared<CellGrid>(renderer.cells());
    }

    lock.lock();
    if (newCells) cells_ = newCells;
    if (complete) {
      latest_.image = std::move(image);
      latest_.stats = stats;
      latest_.request = std::move(request);
      latest_.idleBeforeMs = idleBeforeMs;
      latest_.requestWaitMs = requestWaitMs;
      latest_.publishedAtS = steadyNowS();
      latest_.workerCpuMs = workerCpuMs;
      latest_.methodMse = methodMse;
      latest_.halfScaleMse = halfMse;
      latest_.reusedShare = reusedShare;
      ++latest_.serial;
    }
    if (unshadedStandIn && complete) {
      // The unshaded stand-in is published; build the gradients (seconds on a large scan) with the
      // frame still marked in progress, then render the newest view again, shaded.
      lock.unlock();
      if (onChange) onChange();
      renderer.prepare(latest_.request.settings.threads, /*shading=*/true);
      gradientsReady_ = true;
      lock.lock();
      if (!pending_) pending_ = latest_.request;
    }
    if (complete && predictFlight_ && !pending_ && !stop_ && latest_.request.moving && lastSubmitted_ &&
        lastSubmitted_->moving && takenSerial_ + 1 >= latest_.serial) {
      // The UI is still drawing the last picture: render the next one now, where its camera will be.
      const double nowS = steadyNowS();
      if (nowS - lastSubmitted_->cameraAtS <= kMaxPredictionS) {
        FrameRequest ahead = predictedFlightFrame(*lastSubmitted_, nowS, kMaxPredictionS);
        if (!ahead.sameImageAs(latest_.request)) {
          pending_ = std::move(ahead);
          pendingSinceS_ = nowS;
        }
      }
    }
    inProgress_.reset();
    idleSinceS = steadyNowS();
    if (!pending_) idle_.notify_all();
    if (complete && onChange) {
      lock.unlock();
      onChange();
      lock.lock();
    }
  }
}

}  // namespace corridor::ui
