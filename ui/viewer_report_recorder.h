#pragma once
// Fills the viewer's report (ui/viewer_report.h) from what the frame loop did: the one place that writes
// it. ViewerApp::frame tells it, at the moments they happen, that a UI frame passed, the image changed,
// a still was requested, a picture or tiles reached the screen, the window presented, a scene came in;
// the recorder keeps what it needs between those calls (the stop whose still is awaited, when it was
// requested, the CPU of the threads then). Times are seconds on the UI clock unless named ms.
#include <string>

#include "ui/render_worker.h"
#include "ui/thread_cpu.h"
#include "ui/viewer_report.h"

namespace corridor::ui {

class ViewerReportRecorder {
 public:
  const ViewerReport& report() const { return report_; }
  ViewerReport& report() { return report_; }

  // The volume is read (the first call counts); the window opening on a scene read before it calls
  // this with 0.
  void noteVolumeRead(double nowS);
  // A loaded scene was swapped in (the loader's summary line): its first picture is awaited, and the
  // stop in progress is not measured.
  void noteSceneReady(double nowS, const std::string& loaderLine);
  // The image's source changed under the stop in progress (cleansing switched): its still is not
  // measured.
  void forgetStop() { awaitingSharp_ = false; }

  // A UI frame of dt seconds while a scan was loading.
  void noteLoadingFrame(double dt);
  // The image changed at nowS (anything in the still's request). stillPhase: the frame before was
  // in the still phase; firstLook: the first image of the run; autopilotFlying: the autopilot moved it.
  void noteLookChanged(double nowS, bool stillPhase, bool firstLook, bool autopilotFlying);
  // The camera stopped and the still was requested at nowS.
  void noteStillRequested(double nowS);
  // A UI frame of dt seconds passed: flightFrame (flying, and flying in the frame before too),
  // exactBusy (an exact frame was being cast), idle (everything was settled in the frame before).
  void noteUiFrame(double dt, bool flightFrame, bool exactBusy, bool idle);
  // The worker finished `count` frames while flying (the UI frame shows the newest).
  void noteRendered(int count) { report_.flyingRendered += count; }
  // A new picture is on screen (shown); flying: the camera is moving.
  void notePictureShown(double nowS, const FinishedFrame& shown, bool flying);
  // The still phase's frame at nowS: newFrame (a new picture) or tilesDue (tiles presented) updated the
  // screen, and sharp: the complete still of the stop is on screen now (shown).
  void noteStillProgress(double nowS, double dt, double stopS, bool newFrame, bool tilesDue, bool sharp,
                         const FinishedFrame& shown);
  // The window drew and swapped: drawMs and drawCpuMs its wall and UI-thread CPU time when measured
  // (< 0 when not); flying, stillPhase: the phase of the frame it showed.
  void notePresented(bool flying, bool stillPhase, double drawMs, double drawCpuMs);

 private:
  // The complete still is on screen: what it cost since its request.
  void noteStillCost(const FinishedFrame& shown);

  ViewerReport report_;
  bool awaitingFirstImage_ = true;  // of the scene on screen
  bool awaitingSharp_ = false;      // a stop whose complete still has not been on screen yet
  double lastFlyingPictureS_ = -1;  // -1 after a stop
  double stillRequestedS_ = 0;
  bool firstTilesNoted_ = false;
  ThreadCpuSnapshot stillCpuAtRequest_;  // the process' threads when the still was requested
  int stillPresents_ = 0;                // presents since then
};

}  // namespace corridor::ui
