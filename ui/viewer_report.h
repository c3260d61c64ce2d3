#pragma once
// What a viewer run measured (corridor view --report, --json): how often new pictures reached the
// screen while flying and while still, the UI frame rate, render times per mode and resolution, stop
// to sharp latency and when a scan opened. Times are seconds on the UI clock of ViewerApp::frame
// (0 when the window loop starts) unless named ms.
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace corridor::ui {

struct ViewerReport {
  // Flying: UI frames in which the camera (or anything else in the image) changed.
  // Their durations, from the second frame of each flight on (the first frame's dt is the sleep
  // before the input that started the flight).
  std::vector<double> flyingFrameS;
  std::vector<double> flyingScales;  // scale of each new flight picture shown while flying
  int flyingPictures = 0;            // new pictures shown in those frames
  int flyingRendered = 0;  // frames the worker finished in those frames (a UI frame shows the newest)
  int flyingPresents = 0;  // window draws + swaps in those frames (the other frames only ticked)
  // Where a flight picture's time goes, ms, one entry per flight picture shown while flying: its render,
  // the worker's idle time before it started (no request pending), how long its request had waited for
  // the worker, from the worker publishing it to the UI frame that takes it, and the interval since
  // the flight picture before (same flight); and each window draw + swap while flying.
  std::vector<double> flyingRenderMs, flyingWorkerIdleMs, flyingRequestWaitMs, flyingPickupMs;
  std::vector<double> flyingIntervalMs, flyingPresentMs;
  // Of each of those flight pictures: the render worker thread's CPU time in the render (the render's
  // other threads not included), and the samples integrated per ray (the cast's work, as bench
  // --only prints it).
  std::vector<double> flyingWorkerCpuMs, flyingSamplesPerRay;
  // The UI thread's CPU time over each of those draws + swaps (with LP_NUM_THREADS=0, llvmpipe
  // rasterises on that thread, so this is the whole CPU cost of a present).
  std::vector<double> flyingPresentCpuMs;
  // PSNR (dB) of flight pictures as the window showed them against the exact frame of the same pose at
  // the view's full size (ui/flight_quality.h; scored after the run, every k-th picture shown).
  std::vector<double> flyingPsnrDb;
  // Still: from the camera stopping to the complete still frame of that view on screen.
  std::vector<double> stopToSharpS;
  // Of those stops: from the still's request (the Auto delay over) to the complete still, and from the
  // stop to its first tiles on screen.
  std::vector<double> stillRequestToSharpS, stopToFirstTilesS;
  // Of those stops, what the still cost, from its request to it complete on screen: the still's render
  // (the renderer's wall ms) and its worker thread's CPU; the CPU of the render threads (the worker and
  // every other thread that is not the UI's or llvmpipe's: the render's TBB threads, and the loader and
  // reading workers when they run), of llvmpipe's threads and of the UI thread, and how long the render
  // threads waited on a run queue for a core (ThreadCpuDelta, ms); the window's presents in that time
  // and, per present, the UI thread's CPU.
  std::vector<double> stillRenderMs, stillWorkerCpuMs;
  // The rest of request -> complete: the still's request waiting for the worker (the flight frame in
  // progress being cancelled), and the finished still waiting for the UI frame that takes it, ms.
  std::vector<double> stillStartWaitMs, stillPickupMs;
  std::vector<double> stillRenderThreadsCpuMs, stillLlvmpipeCpuMs, stillUiCpuMs, stillRenderWaitMs;
  std::vector<double> stillPresents, stillPresentCpuMs;
  // The still's camera per stop: position, forward, up (world mm / unit) and vertical field of view
  // (degrees), for `corridor bench --camera/--look/--up/--fov` on the same views.
  struct StillView {
    double position[3], forward[3], up[3], fovDeg;
  };
  std::vector<StillView> stillViews;
  int stopsLeftUnsharp = 0;  // stops the camera left before their still was complete (not in stopToSharpS)
  int stillPictures = 0;     // screen updates (new tiles or frames) during those intervals
  double stillUpdateS = 0;   // the intervals' total length
  std::vector<double> exactBusyFrameS;  // UI frame durations while an exact frame was being cast
  std::vector<double> loadingFrameS;    // UI frame durations while a scan was loading
  // Idle: UI frames drawn after a frame at which everything was settled, and the time they covered.
  int idleFrames = 0;
  double idleS = 0;
  // Render ms per "mode WxH" of every finished frame shown.
  std::map<std::string, std::vector<double>> renderMs;
  // Opening (UI clock): the volume read, its first image on screen, the autopilot flying. Unset when it
  // did not happen in the run.
  std::optional<double> readDoneAtS, firstImageAtS, autopilotAtS;
  std::vector<double> sceneReadyAtS;     // each loaded scene swapped in
  std::vector<std::string> loaderLines;  // the loader's summary per scan

  double flyingPicturesPerS() const;
  double flyingUiFps() const;
  std::string summary() const;  // human-readable, several lines
  std::string json() const;     // one JSON object (see docs/viewer.md)
};

double maxOf(const std::vector<double>& values);

}  // namespace corridor::ui
