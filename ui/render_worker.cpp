#include "ui/render_worker.h"

#include "renderer/renderer.h"

namespace corridor::ui {

bool FrameRequest::sameImageAs(const FrameRequest& other) const {
  return camera == other.camera && settings == other.settings && tf == other.tf;
}

struct RenderWorker::RendererBox {
  Renderer renderer;
};

RenderWorker::RenderWorker(std::shared_ptr<const Volume> volume, const TransferFunction& tf)
    : volume_(std::move(volume)), box_(std::make_unique<RendererBox>()) {
  box_->renderer.setVolume(volume_);
  box_->renderer.setTransferFunction(tf);
  box_->renderer.prepare(0, /*shading=*/true);  // classification and gradients off the UI path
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
  if (pending_ && pending_->sameImageAs(request)) return;
  if (!pending_ && inProgress_ && inProgress_->sameImageAs(request)) return;
  if (!pending_ && !inProgress_ && latest_.image && latest_.request.sameImageAs(request)) return;
  // A preview in progress is finished when another preview follows (so flying keeps showing images);
  // anything else no longer wanted is cancelled: an exact frame after a move, or the preview in the
  // way of the exact frame once the camera stops.
  bool previewAfterPreview = inProgress_ && inProgress_->settings.mode == RenderMode::Preview &&
                             request.settings.mode == RenderMode::Preview;
  if (inProgress_ && !inProgress_->sameImageAs(request) && !previewAfterPreview) cancel_ = true;
  pending_ = request;
  wake_.notify_all();
}

FinishedFrame RenderWorker::latest() const {
  std::lock_guard lock(mutex_);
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

std::shared_ptr<const CellGrid> RenderWorker::cells() const {
  std::lock_guard lock(mutex_);
  return cells_;
}

void RenderWorker::run() {
  Renderer& renderer = box_->renderer;
  uint64_t classifiedFor = renderer.transferFunction().opacityHash();
  std::unique_lock lock(mutex_);
  while (true) {
    wake_.wait(lock, [this] { return stop_ || pending_.has_value(); });
    if (stop_) return;
    FrameRequest request = std::move(*pending_);
    pending_.reset();
    inProgress_ = request;
    cancel_ = false;
    tilesDone_ = 0;
    tilesTotal_ = 0;
    lock.unlock();

    renderer.setTransferFunction(request.tf);
    auto image = std::make_shared<Image>();
    FrameStats stats;
    RenderControl control;
    control.cancel = &cancel_;
    control.onTile = [this](int done, int total) {
      tilesDone_ = done;
      tilesTotal_ = total;
    };
    bool complete = renderer.render(request.camera, request.settings, *image, stats, nullptr, control);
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
      ++latest_.serial;
    }
    inProgress_.reset();
    if (!pending_) idle_.notify_all();
  }
}

}  // namespace corridor::ui
