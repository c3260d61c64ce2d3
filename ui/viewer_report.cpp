#include "ui/viewer_report.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <numeric>
#include <sstream>

#include "io/median.h"

namespace corridor::ui {

namespace {

double sum(const std::vector<double>& v) {
  return std::accumulate(v.begin(), v.end(), 0.0);
}

double fpsOf(const std::vector<double>& frames) {
  double s = sum(frames);
  return s > 0 ? double(frames.size()) / s : 0.0;
}

std::string number(double v, int decimals = 3) {
  if (!std::isfinite(v)) return "null";
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(decimals);
  out << v;
  return out.str();
}

std::string optionalNumber(const std::optional<double>& v) {
  return v ? number(*v) : "null";
}

std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out + "\"";
}

}  // namespace

double maxOf(const std::vector<double>& values) {
  return values.empty() ? 0.0 : *std::max_element(values.begin(), values.end());
}

double ViewerReport::flyingPicturesPerS() const {
  double s = sum(flyingFrameS);
  return s > 0 ? flyingPictures / s : 0.0;
}

double ViewerReport::flyingUiFps() const {
  return fpsOf(flyingFrameS);
}

std::string ViewerReport::summary() const {
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(1);
  double flyingS = sum(flyingFrameS);
  out << "flying: " << flyingPicturesPerS() << " new pictures/s, UI " << flyingUiFps() << " fps ("
      << flyingFrameS.size() << " frames over " << flyingS << " s, slowest " << 1000.0 * maxOf(flyingFrameS)
      << " ms; " << (flyingS > 0 ? flyingPresents / flyingS : 0.0) << " presented/s), median preview scale "
      << std::setprecision(2) << median(flyingScales) << std::setprecision(1) << "\n";
  out << "flying picture (medians): interval " << median(flyingIntervalMs) << " ms = render "
      << median(flyingRenderMs) << " ms + worker idle " << median(flyingWorkerIdleMs) << " ms (+ UI pickup "
      << median(flyingPickupMs) << " ms); request age at start " << median(flyingRequestWaitMs)
      << " ms; window draw + swap " << median(flyingPresentMs) << " ms (UI thread CPU "
      << median(flyingPresentCpuMs) << " ms)\n";
  out << "flying render (medians): worker thread CPU " << median(flyingWorkerCpuMs) << " ms of "
      << median(flyingRenderMs) << " ms; " << median(flyingSamplesPerRay) << " samples per ray\n";
  if (!flyingPsnrDb.empty())
    out << "flying quality: PSNR " << median(flyingPsnrDb) << " dB median, "
        << *std::min_element(flyingPsnrDb.begin(), flyingPsnrDb.end()) << " dB min over "
        << flyingPsnrDb.size()
        << " pictures as shown, against the exact frame of the same pose at the view's size\n";
  out << "still: camera stopped -> complete full-resolution frame on screen " << 1000.0 * median(stopToSharpS)
      << " ms median, " << 1000.0 * maxOf(stopToSharpS) << " ms max over " << stopToSharpS.size()
      << " stops (" << stopsLeftUnsharp << " more left before sharp); "
      << (stillUpdateS > 0 ? stillPictures / stillUpdateS : 0.0) << " screen updates/s while it renders\n";
  out << "still (medians): requested (Auto delay over) -> complete " << 1000.0 * median(stillRequestToSharpS)
      << " ms; stop -> first tiles on screen " << 1000.0 * median(stopToFirstTilesS) << " ms\n";
  if (!stillRenderMs.empty())
    out << "still cost (medians): render " << median(stillRenderMs) << " ms (worker thread CPU "
        << median(stillWorkerCpuMs) << " ms), waited to start " << median(stillStartWaitMs)
        << " ms, to be taken " << median(stillPickupMs) << " ms; CPU from request to sharp: render threads "
        << median(stillRenderThreadsCpuMs) << " ms (waited for a core " << median(stillRenderWaitMs)
        << " ms), llvmpipe " << median(stillLlvmpipeCpuMs) << " ms, UI thread " << median(stillUiCpuMs)
        << " ms; " << median(stillPresents) << " presents (UI thread CPU " << median(stillPresentCpuMs)
        << " ms each)\n";
  for (const StillView& v : stillViews) {
    out << "still view: --camera " << v.position[0] << "," << v.position[1] << "," << v.position[2]
        << " --look " << v.position[0] + v.forward[0] << "," << v.position[1] + v.forward[1] << ","
        << v.position[2] + v.forward[2] << " --up " << v.up[0] << "," << v.up[1] << "," << v.up[2]
        << " --fov " << v.fovDeg << "\n";
  }
  out << "UI fps while an exact frame renders: " << fpsOf(exactBusyFrameS) << " (" << exactBusyFrameS.size()
      << " frames)\n";
  out << "idle: " << (idleS > 0 ? idleFrames / idleS : 0.0) << " UI frames/s while nothing changed ("
      << idleFrames << " frames over " << idleS << " s)\n";
  for (const auto& [key, ms] : renderMs)
    out << "render " << key << ": " << median(ms) << " ms median over " << ms.size() << " frames\n";
  if (!loadingFrameS.empty())
    out << "UI fps while loading: " << fpsOf(loadingFrameS) << " (" << loadingFrameS.size()
        << " frames, slowest " << 1000.0 * maxOf(loadingFrameS) << " ms)\n";
  for (const std::string& line : loaderLines) out << "loader: " << line << "\n";
  auto at = [](const std::optional<double>& t) {
    return t ? number(*t, 2) + " s" : std::string("not reached");
  };
  out << "open (UI clock): volume read " << at(readDoneAtS) << ", first image " << at(firstImageAtS)
      << ", autopilot flying " << at(autopilotAtS) << "\n";
  return out.str();
}

std::string ViewerReport::json() const {
  std::ostringstream out;
  out << "{\n  \"flying\": {\"pictures_per_s\": " << number(flyingPicturesPerS())
      << ", \"ui_fps\": " << number(flyingUiFps())
      << ", \"preview_scale_median\": " << (flyingScales.empty() ? "null" : number(median(flyingScales)))
      << ", \"frames\": " << flyingFrameS.size()
      << ", \"presents_per_s\": " << number(sum(flyingFrameS) > 0 ? flyingPresents / sum(flyingFrameS) : 0.0)
      << ", \"rendered_per_s\": " << number(sum(flyingFrameS) > 0 ? flyingRendered / sum(flyingFrameS) : 0.0)
      << ", \"pictures\": " << flyingPictures << ", \"seconds\": " << number(sum(flyingFrameS))
      << ", \"interval_ms_median\": " << number(median(flyingIntervalMs))
      << ", \"render_ms_median\": " << number(median(flyingRenderMs))
      << ", \"worker_idle_ms_median\": " << number(median(flyingWorkerIdleMs))
      << ", \"pickup_ms_median\": " << number(median(flyingPickupMs))
      << ", \"request_age_ms_median\": " << number(median(flyingRequestWaitMs))
      << ", \"present_ms_median\": " << number(median(flyingPresentMs))
      << ", \"present_cpu_ms_median\": " << number(median(flyingPresentCpuMs))
      << ", \"render_worker_cpu_ms_median\": " << number(median(flyingWorkerCpuMs))
      << ", \"samples_per_ray_median\": " << number(median(flyingSamplesPerRay))
      << ", \"ui_frame_ms_max\": " << (flyingFrameS.empty() ? "null" : number(1000.0 * maxOf(flyingFrameS)))
      << ", \"psnr_db_median\": " << (flyingPsnrDb.empty() ? "null" : number(median(flyingPsnrDb)))
      << ", \"psnr_db_min\": "
      << (flyingPsnrDb.empty() ? "null" : number(*std::min_element(flyingPsnrDb.begin(), flyingPsnrDb.end())))
      << ", \"psnr_pictures_scored\": " << flyingPsnrDb.size() << "},\n";
  out << "  \"still\": {\"stop_to_sharp_ms_median\": "
      << (stopToSharpS.empty() ? "null" : number(1000.0 * median(stopToSharpS)))
      << ", \"stop_to_sharp_ms_max\": "
      << (stopToSharpS.empty() ? "null" : number(1000.0 * maxOf(stopToSharpS)))
      << ", \"stops\": " << stopToSharpS.size() << ", \"stops_left_unsharp\": " << stopsLeftUnsharp
      << ", \"pictures_per_s\": " << number(stillUpdateS > 0 ? stillPictures / stillUpdateS : 0.0)
      << ", \"ui_fps_while_exact_renders\": " << number(fpsOf(exactBusyFrameS)) << ", \"ui_frame_ms_max\": "
      << (exactBusyFrameS.empty() ? "null" : number(1000.0 * maxOf(exactBusyFrameS)))
      << ", \"request_to_sharp_ms_median\": "
      << (stillRequestToSharpS.empty() ? "null" : number(1000.0 * median(stillRequestToSharpS)))
      << ", \"first_tiles_ms_median\": "
      << (stopToFirstTilesS.empty() ? "null" : number(1000.0 * median(stopToFirstTilesS)));
  auto medianOrNull = [](const std::vector<double>& v) {
    return v.empty() ? std::string("null") : number(median(v));
  };
  out << ", \"render_ms_median\": " << medianOrNull(stillRenderMs)
      << ", \"worker_cpu_ms_median\": " << medianOrNull(stillWorkerCpuMs)
      << ", \"start_wait_ms_median\": " << medianOrNull(stillStartWaitMs)
      << ", \"pickup_ms_median\": " << medianOrNull(stillPickupMs)
      << ", \"render_threads_cpu_ms_median\": " << medianOrNull(stillRenderThreadsCpuMs)
      << ", \"render_threads_wait_ms_median\": " << medianOrNull(stillRenderWaitMs)
      << ", \"llvmpipe_cpu_ms_median\": " << medianOrNull(stillLlvmpipeCpuMs)
      << ", \"ui_cpu_ms_median\": " << medianOrNull(stillUiCpuMs)
      << ", \"presents_median\": " << medianOrNull(stillPresents)
      << ", \"present_cpu_ms_median\": " << medianOrNull(stillPresentCpuMs) << ", \"views\": [";
  for (size_t i = 0; i < stillViews.size(); ++i) {
    const StillView& v = stillViews[i];
    out << (i ? ", " : "") << "{\"position\": [" << number(v.position[0], 4) << ", "
        << number(v.position[1], 4) << ", " << number(v.position[2], 4) << "], \"forward\": ["
        << number(v.forward[0], 6) << ", " << number(v.forward[1], 6) << ", " << number(v.forward[2], 6)
        << "], \"up\": [" << number(v.up[0], 6) << ", " << number(v.up[1], 6) << ", " << number(v.up[2], 6)
        << "], \"fov_deg\": " << number(v.fovDeg) << "}";
  }
  out << "]},\n";
  out << "  \"idle\": {\"ui_fps\": " << number(idleS > 0 ? idleFrames / idleS : 0.0)
      << ", \"frames\": " << idleFrames << ", \"seconds\": " << number(idleS) << "},\n";
  out << "  \"render_ms\": {";
  bool first = true;
  for (const auto& [key, ms] : renderMs) {
    out << (first ? "\n" : ",\n") << "    " << quoted(key) << ": {\"median\": " << number(median(ms))
        << ", \"frames\": " << ms.size() << "}";
    first = false;
  }
  out << (first ? "},\n" : "\n  },\n");
  out << "  \"open\": {\"read_s\": " << optionalNumber(readDoneAtS)
      << ", \"first_image_s\": " << optionalNumber(firstImageAtS)
      << ", \"autopilot_s\": " << optionalNumber(autopilotAtS)
      << ", \"loading_ui_fps\": " << number(fpsOf(loadingFrameS)) << ", \"loader\": [";
  for (size_t i = 0; i < loaderLines.size(); ++i) out << (i ? ", " : "") << quoted(loaderLines[i]);
  out << "]}\n}\n";
  return out.str();
}

}  // namespace corridor::ui
