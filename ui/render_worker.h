#pragma once
// The render thread: owns a corridor::Renderer and renders the latest requested frame while the UI
// thread keeps drawing. A new request that differs from the frame in progress cancels it
// (RenderControl::cancel), so a camera move never waits for a still frame, except that a moving frame
// followed by another moving frame finishes (otherwise continuous flight would never show a frame).
// Only the newest pending request is kept. The UI only hands over parameter structs and reads back
// finished images; it never touches the renderer.
//
// Progressive frames (the sharp still): each tile is copied, as the renderer reports it finished, from
// the image being rendered into a second buffer, the tile sheet; the UI collects the tiles that are new
// since its last look from that sheet (collectTiles), never from the image still being written.
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <glm/vec3.hpp>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "renderer/camera.h"
#include "renderer/cell_grid.h"
#include "renderer/frame_stats.h"
#include "renderer/image.h"
#include "renderer/render_settings.h"
#include "renderer/renderer.h"
#include "renderer/transfer_function.h"
#include "renderer/volume.h"
#include "ui/frame_budget.h"

namespace corridor::ui {

struct FrameRequest {
  Camera camera;
  RenderSettings settings;
  TransferFunction tf;
  bool moving = false;       // a flight frame: finishes even when the next flight frame is requested
  bool progressive = false;  // publish finished tiles to the tile sheet while it renders
  double scale = 1.0;        // settings' size as a share of the window's (for the presenter and reports)
  // Preview flight frames: > 0 casts them refined (renderer/refined_frame.h) with this colour threshold.
  int refineThreshold = 0;
  // Preview flight frames: > 0 makes them from the last flight picture (renderer/reprojection.h) with
  // this age bound, casting only the pixels it cannot reuse.
  int reuseMaxAge = 0;
  // Flight frames: measure FinishedFrame::halfScaleMse (the budget chooses among methods).
  bool measureError = false;
  // Flight frames: how the camera moves (world mm and unit vectors per second, from the UI's last
  // frames) and when it was at `camera` (steadyNowS). The worker extrapolates from them to render the
  // next flight picture at once (see setFlightPrediction). They do not change the image.
  glm::dvec3 positionPerS{0.0}, forwardPerS{0.0}, upPerS{0.0};
  double cameraAtS = 0;
  // Same camera, settings, transfer function, refinement and reuse (moving, progressive and scale do
  // not change pixels).
  bool sameImageAs(const FrameRequest& other) const;
};

// The flight frame `request` with its camera carried on along its rates to atS (at most maxAheadS
// past request.cameraAtS, and not before it); forward and up stay unit and orthogonal. The request
// itself when it has no rates.
FrameRequest predictedFlightFrame(const FrameRequest& request, double atS, double maxAheadS);

// Finished tiles of the progressive frame in progress, copied out of the tile sheet.
struct TileUpdate {
  struct Tile {
    TileRect rect;
    std::vector<uint8_t> rgba;  // rect's pixels, rows top-down
  };
  uint64_t frameId = 0;  // changes with every progressive frame; 0: none yet
  FrameRequest request;  // what the frame shows
  int width = 0, height = 0;
  int tilesDone = 0, tilesTotal = 0;
  std::vector<Tile> tiles;  // not drawn yet (all of the frame's so far when frameId changed)
};

struct FinishedFrame {
  std::shared_ptr<const Image> image;  // null until the first frame finishes
  FrameStats stats;
  FrameRequest request;  // what it shows
  uint64_t serial = 0;   // grows with every finished frame
  // Where the time between pictures goes (the report): the worker's idle time before it started this
  // frame (no request pending), how long its request had waited for the worker, and when the frame
  // was published (steadyNowS).
  double idleBeforeMs = 0, requestWaitMs = 0;
  double publishedAtS = 0;
  // CPU time the worker thread spent in the render call (CLOCK_THREAD_CPUTIME_ID; the render's other
  // threads not included), ms: set against stats.ms it says whether a slow frame did more work or
  // waited for a core.
  double workerCpuMs = 0;
  // Flight frames: the method's own error measured on this picture and the picture's halved-scale
  // error (FlightMeasure; < 0: not measured), and the share of its pixels reused from the last picture.
  double methodMse = -1, halfScaleMse = -1;
  double reusedShare = 0;
};

// How a flight request is made: the budget's method for a preview flight frame (refined at
// settings.refineThreshold, reprojected with settings.reuseMaxAge, or cast in full).
void applyFlightChoice(FrameRequest& request, const FlightChoice& choice,
                       const FrameBudgetSettings& settings);
// The budget's record of a finished flight frame.
FlightMeasure flightMeasure(const FinishedFrame& frame);

// Seconds on std::chrono::steady_clock: the clock of FinishedFrame's timings.
double steadyNowS();

// What the worker is doing now, for the panel.
struct WorkerProgress {
  bool busy = false;
  RenderMode mode = RenderMode::Preview;
  int tilesDone = 0, tilesTotal = 0;
};

class RenderWorker {
 public:
  // Classifies the volume for tf before returning, so cells() is ready for the lumen guard. The
  // shading gradients are built here too, unless deferGradients: then (a large scan opening) the first
  // frame is rendered unshaded, the gradients are built right after it, and that view is rendered
  // again shaded, so a picture appears seconds earlier.
  RenderWorker(std::shared_ptr<const Volume> volume, const TransferFunction& tf, bool deferGradients = false);
  ~RenderWorker();
  RenderWorker(const RenderWorker&) = delete;
  RenderWorker& operator=(const RenderWorker&) = delete;

  // Replaces any pending request; cancels the frame in progress as described above.
  // Requests equal to the last finished or in-progress frame are ignored.
  void submit(const FrameRequest& request);
  // Newest finished frame (cancelled frames are never published).
  FinishedFrame latest() const;
  WorkerProgress progress() const;
  // Appends the tiles finished since the last call to update.tiles (the caller clears them once it has
  // drawn them); when a new progressive frame started, update.frameId changes and its tiles are the
  // ones of that frame so far. Returns true when there is anything new.
  bool collectTiles(TileUpdate& update);
  // Tests: stop every progressive frame after this many tiles (0 = no limit), so a screenshot can show
  // a frame in progress deterministically (with one render thread, tiles finish in order).
  void setProgressiveTileLimitForTests(int tiles) { tileLimit_ = tiles; }
  // Called (on the render thread) after each finished frame, e.g. to wake a UI loop that sleeps while
  // nothing changes (not per tile: the UI picks tiles up at its own pace). Takes effect from the next
  // frame.
  void setOnChange(std::function<void()> onChange);
  // Flight prediction (off by default; `corridor view --flight-prediction`): when a flight frame finishes and
  // the UI has not asked for the next one yet (it is still drawing the last), the worker renders the next at
  // once, with the camera of the UI's newest flight request carried on to that moment
  // (predictedFlightFrame), at most kMaxPredictionS ahead of it, instead of waiting idle for the UI.
  // The UI's own request, when it comes, replaces the prediction as the next frame. Only one frame
  // ahead: not when the UI has not taken (latest()) the frame before the one just finished, since a
  // second frame ahead would be replaced unseen and take the cores from the window's drawing.
  void setFlightPrediction(bool on) { predictFlight_ = on; }
  static constexpr double kMaxPredictionS = 0.1;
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
  double pendingSinceS_ = 0;  // when pending_ was last replaced
  std::optional<FrameRequest> inProgress_;
  FinishedFrame latest_;
  std::shared_ptr<const CellGrid> cells_;
  std::atomic<bool> cancel_{false};
  std::atomic<int> tilesDone_{0}, tilesTotal_{0};
  std::atomic<int> tileLimit_{0};
  std::atomic<bool> predictFlight_{false};
  mutable uint64_t takenSerial_ = 0;           // the newest serial latest() has returned
  std::optional<FrameRequest> lastSubmitted_;  // the UI's newest request
  bool gradientsReady_ = true;                 // render thread only
  // Images to render into again (render thread only): a frame needs one of its size that nobody else
  // holds any more (use_count 1), whose pixels the renderer then overwrites without allocating and
  // filling 8 MB at 1024x1024 first. Up to kSpareImages; the smallest unused one makes room, so the
  // still's size survives the flight frames' changing sizes.
  std::shared_ptr<Image> imageFor(int width, int height);
  std::vector<std::shared_ptr<Image>> images_;
  static constexpr size_t kSpareImages = 4;
  std::function<void()> onChange_;
  struct TileSheet {
    uint64_t frameId = 0;
    FrameRequest request;
    int width = 0, height = 0;
    std::vector<uint8_t> rgba;    // the second buffer: only finished tiles are ever copied in
    std::vector<TileRect> fresh;  // finished since the last collectTiles
  } sheet_;
  bool stop_ = false;
  std::thread thread_;
  struct RendererBox;
  std::unique_ptr<RendererBox> box_;
};

}  // namespace corridor::ui
