#include "ui/viewer_report_recorder.h"

#include <algorithm>

namespace corridor::ui {

void ViewerReportRecorder::noteVolumeRead(double nowS) {
  if (!report_.readDoneAtS) report_.readDoneAtS = nowS;
}

void ViewerReportRecorder::noteSceneReady(double nowS, const std::string& loaderLine) {
  awaitingSharp_ = false;
  awaitingFirstImage_ = true;
  report_.sceneReadyAtS.push_back(nowS);
  report_.loaderLines.push_back(loaderLine);
}

void ViewerReportRecorder::noteLoadingFrame(double dt) {
  if (dt > 0) report_.loadingFrameS.push_back(dt);
}

void ViewerReportRecorder::noteLookChanged(double nowS, bool stillPhase, bool firstLook,
                                           bool autopilotFlying) {
  // Moving again before the still of the last stop was complete on screen.
  if (awaitingSharp_ && stillPhase) ++report_.stopsLeftUnsharp;
  if (!firstLook) awaitingSharp_ = true;
  if (autopilotFlying && !report_.autopilotAtS) report_.autopilotAtS = nowS;
}

void ViewerReportRecorder::noteStillRequested(double nowS) {
  lastFlyingPictureS_ = -1;
  stillRequestedS_ = nowS;
  firstTilesNoted_ = false;
  stillCpuAtRequest_ = takeThreadCpuSnapshot();
  stillPresents_ = 0;
}

void ViewerReportRecorder::noteUiFrame(double dt, bool flightFrame, bool exactBusy, bool idle) {
  if (dt <= 0) return;
  if (flightFrame) report_.flyingFrameS.push_back(dt);
  if (exactBusy) report_.exactBusyFrameS.push_back(dt);
  if (idle) {
    ++report_.idleFrames;
    report_.idleS += dt;
  }
}

void ViewerReportRecorder::notePictureShown(double nowS, const FinishedFrame& shown, bool flying) {
  if (awaitingFirstImage_) {
    report_.firstImageAtS = report_.firstImageAtS.value_or(nowS);  // the first scan's
    awaitingFirstImage_ = false;
  }
  const FrameRequest& r = shown.request;
  const double ms = shown.stats.ms;
  report_
      .renderMs[std::string(toString(r.settings.mode)) + " " + std::to_string(r.settings.width) + "x" +
                std::to_string(r.settings.height)]
      .push_back(ms);
  if (!r.moving || !flying) return;
  ++report_.flyingPictures;
  report_.flyingScales.push_back(r.scale);
  report_.flyingRenderMs.push_back(ms);
  report_.flyingWorkerCpuMs.push_back(shown.workerCpuMs);
  report_.flyingSamplesPerRay.push_back(shown.stats.samplesPerRay());
  report_.flyingWorkerIdleMs.push_back(shown.idleBeforeMs);
  report_.flyingRequestWaitMs.push_back(shown.requestWaitMs);
  report_.flyingPickupMs.push_back(1000.0 * std::max(0.0, steadyNowS() - shown.publishedAtS));
  if (lastFlyingPictureS_ >= 0) report_.flyingIntervalMs.push_back(1000.0 * (nowS - lastFlyingPictureS_));
  lastFlyingPictureS_ = nowS;
}

void ViewerReportRecorder::noteStillProgress(double nowS, double dt, double stopS, bool newFrame,
                                             bool tilesDue, bool sharp, const FinishedFrame& shown) {
  if (!awaitingSharp_) return;
  report_.stillUpdateS += dt;
  if (newFrame || tilesDue) ++report_.stillPictures;
  if (tilesDue && !firstTilesNoted_) {
    report_.stopToFirstTilesS.push_back(nowS - stopS);
    firstTilesNoted_ = true;
  }
  if (sharp) {
    report_.stopToSharpS.push_back(nowS - stopS);
    report_.stillRequestToSharpS.push_back(nowS - stillRequestedS_);
    noteStillCost(shown);
    awaitingSharp_ = false;
  }
}

void ViewerReportRecorder::notePresented(bool flying, bool stillPhase, double drawMs, double drawCpuMs) {
  if (flying) {
    ++report_.flyingPresents;
    if (drawMs >= 0) report_.flyingPresentMs.push_back(drawMs);
    if (drawCpuMs >= 0) report_.flyingPresentCpuMs.push_back(drawCpuMs);
  } else if (awaitingSharp_ && stillPhase) {  // a present while the still is being cast
    ++stillPresents_;
    if (drawCpuMs >= 0) report_.stillPresentCpuMs.push_back(drawCpuMs);
  }
}

void ViewerReportRecorder::noteStillCost(const FinishedFrame& shown) {
  report_.stillRenderMs.push_back(shown.stats.ms);
  report_.stillWorkerCpuMs.push_back(shown.workerCpuMs);
  report_.stillStartWaitMs.push_back(shown.requestWaitMs);
  report_.stillPickupMs.push_back(1000.0 * std::max(0.0, steadyNowS() - shown.publishedAtS));
  report_.stillPresents.push_back(stillPresents_);
  const ThreadCpuSnapshot now = takeThreadCpuSnapshot();
  if (stillCpuAtRequest_.valid && now.valid) {
    const ThreadCpuDelta d = threadCpuBetween(stillCpuAtRequest_, now);
    report_.stillRenderThreadsCpuMs.push_back(d.run(ThreadRole::Render) + d.run(ThreadRole::Other));
    report_.stillRenderWaitMs.push_back(d.wait(ThreadRole::Render) + d.wait(ThreadRole::Other));
    report_.stillLlvmpipeCpuMs.push_back(d.run(ThreadRole::Llvmpipe));
    report_.stillUiCpuMs.push_back(d.run(ThreadRole::Ui));
  }
  const Camera& c = shown.request.camera;
  report_.stillViews.push_back(ViewerReport::StillView{{c.position.x, c.position.y, c.position.z},
                                                       {c.forward.x, c.forward.y, c.forward.z},
                                                       {c.up.x, c.up.y, c.up.z},
                                                       c.verticalFovDeg});
}

}  // namespace corridor::ui
