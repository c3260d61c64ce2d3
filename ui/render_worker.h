#pragma once
// The render thread: owns a corridor::Renderer and renders the latest requested frame while the UI
// thread keeps drawing. A new request that differs from the frame in progress cancels it
// (RenderControl::cancel), so a camera move never waits for an exact frame, except that a preview
// followed by another preview finishes (otherwise continuous flight would never show a frame).
// Only the newest pending request is kept. The UI only hands over
// parameter structs and reads back finished images; it never touches the renderer.
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "renderer/camera.h"
#include "renderer/cell_grid.h"
#include "renderer/frame_stats.h"
#include "renderer/image.h"
#include "renderer/render_settings.h"
#include "renderer/transfer_function.h"
#include "renderer/volume.h"

namespace corridor::ui {

struct FrameRequest {
  Camera camera;
  RenderSettings settings;
  TransferFunction tf;
  bool sameImageAs(const FrameRequest& other) const;
};

struct FinishedFrame {
  std::shared_ptr<const Image> image;  // null until the first frame finishes
  FrameStats stats;
  FrameRequest request;  // what it shows
  uint64_t serial = 0;   // grows with every finished frame
};

// What the worker is doing now, for the panel.
struct WorkerProgress {
  bool busy = false;
  RenderMode mode = RenderMode::Preview;
  int tilesDone = 0, tilesTotal = 0;
};

class RenderWorker {
 public:
  // Classifies the volume for tf before returning, so cells() is ready for the lumen guard.
  RenderWorker(std::shared_ptr<const Volume> volume, const TransferFunction& tf);
  ~RenderWorker();
  RenderWorker(const RenderWorker&) = delete;
  RenderWorker& operator=(const RenderWorker&) = delete;

  // Replaces any pending request; cancels the frame in progress as described above.
  // Requests equal to the last finished or in-progress frame are ignored.
  void submit(const FrameRequest& request);
  // Newest finished frame (cancelled frames are never published).
  FinishedFrame latest() const;
  WorkerProgress progress() const;
  // Blocks until nothing is pending or rendering (headless runs use this to be deterministic).
  void waitIdle();
  // Space classification of the current transfer function, copied out after each reclassification.
  std::shared_ptr<const CellGrid> cells() const;

 private:
  void run();
  std::shared_ptr<const Volume> volume_;
  mutable std::mutex mutex_;
  std::condition_variable wake_, idle_;
  std::optional<FrameRequest> pending_;
  std::optional<FrameRequest> inProgress_;
  FinishedFrame latest_;
  std::shared_ptr<const CellGrid> cells_;
  std::atomic<bool> cancel_{false};
  std::atomic<int> tilesDone_{0}, tilesTotal_{0};
  bool stop_ = false;
  std::thread thread_;
  struct RendererBox;
  std::unique_ptr<RendererBox> box_;
};

}  // namespace corridor::ui
