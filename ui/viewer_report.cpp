#include "ui/viewer_report.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <numeric>
#include <sstream>

#include "io/median.h"

namespace corridor::ui {

namespace {

// Keys in the order the report has always listed them.
using Json = nlohmann::ordered_json;

double sum(const std::vector<double>& v) {
  return std::accumulate(v.begin(), v.end(), 0.0);
}

double fpsOf(const std::vector<double>& frames) {
  double s = sum(frames);
  return s > 0 ? double(frames.size()) / s : 0.0;
}

// A number for the report: null when not finite (writeJson decides its decimals).
Json number(double v) {
  return std::isfinite(v) ? Json(v) : Json(nullptr);
}

Json optionalNumber(const std::optional<double>& v) {
  return v ? number(*v) : Json(nullptr);
}

// The median, or null when there is nothing to take it of.
Json medianOrNull(const std::vector<double>& v, double factor = 1.0) {
  return v.empty() ? Json(nullptr) : number(factor * median(v));
}

Json maxOrNull(const std::vector<double>& v, double factor = 1.0) {
  return v.empty() ? Json(nullptr) : number(factor * maxOf(v));
}

// Decimals of the numbers under a key: camera positions (world mm) 4, directions 6, the rest 3.
int decimalsUnder(const std::string& key) {
  return key == "position" ? 4 : key == "forward" || key == "up" ? 6 : 3;
}

// Writes j in the report's layout: the members of the top-level object one per line, and so the entries
// of any object whose values are all objects (render_ms); every other object and array on one line
// with ", " between its items; fractional numbers with a fixed count of decimals (decimalsUnder).
// Keys and strings are nlohmann's own text (invalid UTF-8 in a path replaced, not thrown).
void writeJson(std::ostream& out, const Json& j, int indent, int decimals) {
  if (j.is_object()) {
    const bool perLine =
        !j.empty() && std::all_of(j.begin(), j.end(), [](const Json& v) { return v.is_object(); });
    const std::string pad(size_t(indent) + 2, ' ');
    out << '{';
    bool first = true;
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (!first) out << ',';
      if (perLine)
        out << '\n' << pad;
      else if (!first)
        out << ' ';
      out << Json(it.key()).dump(-1, ' ', false, Json::error_handler_t::replace) << ": ";
      writeJson(out, it.value(), indent + 2, decimalsUnder(it.key()));
      first = false;
    }
    if (perLine) out << '\n' << std::string(size_t(indent), ' ');
    out << '}';
  } else if (j.is_array()) {
    out << '[';
    for (size_t i = 0; i < j.size(); ++i) {
      if (i) out << ", ";
      writeJson(out, j[i], indent + 2, decimals);
    }
    out << ']';
  } else if (j.is_number_float()) {
    out << std::fixed << std::setprecision(decimals) << j.get<double>();
  } else {
    out << j.dump(-1, ' ', false, Json::error_handler_t::replace);
  }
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
    std::ostringstream text;
    text << std::fixed << std::setprecision(2) << t.value_or(0) << " s";
    return t ? text.str() : std::string("not reached");
  };
  out << "open (UI clock): volume read " << at(readDoneAtS) << ", first image " << at(firstImageAtS)
      << ", autopilot flying " << at(autopilotAtS) << "\n";
  return out.str();
}

std::string ViewerReport::json() const {
  const double flyingS = sum(flyingFrameS);
  Json flying;
  flying["pictures_per_s"] = number(flyingPicturesPerS());
  flying["ui_fps"] = number(flyingUiFps());
  flying["preview_scale_median"] = medianOrNull(flyingScales);
  flying["frames"] = flyingFrameS.size();
  flying["presents_per_s"] = number(flyingS > 0 ? flyingPresents / flyingS : 0.0);
  flying["rendered_per_s"] = number(flyingS > 0 ? flyingRendered / flyingS : 0.0);
  flying["pictures"] = flyingPictures;
  flying["seconds"] = number(flyingS);
  flying["interval_ms_median"] = number(median(flyingIntervalMs));
  flying["render_ms_median"] = number(median(flyingRenderMs));
  flying["worker_idle_ms_median"] = number(median(flyingWorkerIdleMs));
  flying["pickup_ms_median"] = number(median(flyingPickupMs));
  flying["request_age_ms_median"] = number(median(flyingRequestWaitMs));
  flying["present_ms_median"] = number(median(flyingPresentMs));
  flying["present_cpu_ms_median"] = number(median(flyingPresentCpuMs));
  flying["render_worker_cpu_ms_median"] = number(median(flyingWorkerCpuMs));
  flying["samples_per_ray_median"] = number(median(flyingSamplesPerRay));
  flying["ui_frame_ms_max"] = maxOrNull(flyingFrameS, 1000.0);
  flying["psnr_db_median"] = medianOrNull(flyingPsnrDb);
  flying["psnr_db_min"] = flyingPsnrDb.empty()
                              ? Json(nullptr)
                              : number(*std::min_element(flyingPsnrDb.begin(), flyingPsnrDb.end()));
  flying["psnr_pictures_scored"] = flyingPsnrDb.size();

  Json still;
  still["stop_to_sharp_ms_median"] = medianOrNull(stopToSharpS, 1000.0);
  still["stop_to_sharp_ms_max"] = maxOrNull(stopToSharpS, 1000.0);
  still["stops"] = stopToSharpS.size();
  still["stops_left_unsharp"] = stopsLeftUnsharp;
  still["pictures_per_s"] = number(stillUpdateS > 0 ? stillPictures / stillUpdateS : 0.0);
  still["ui_fps_while_exact_renders"] = number(fpsOf(exactBusyFrameS));
  still["ui_frame_ms_max"] = maxOrNull(exactBusyFrameS, 1000.0);
  still["request_to_sharp_ms_median"] = medianOrNull(stillRequestToSharpS, 1000.0);
  still["first_tiles_ms_median"] = medianOrNull(stopToFirstTilesS, 1000.0);
  still["render_ms_median"] = medianOrNull(stillRenderMs);
  still["worker_cpu_ms_median"] = medianOrNull(stillWorkerCpuMs);
  still["start_wait_ms_median"] = medianOrNull(stillStartWaitMs);
  still["pickup_ms_median"] = medianOrNull(stillPickupMs);
  still["render_threads_cpu_ms_median"] = medianOrNull(stillRenderThreadsCpuMs);
  still["render_threads_wait_ms_median"] = medianOrNull(stillRenderWaitMs);
  still["llvmpipe_cpu_ms_median"] = medianOrNull(stillLlvmpipeCpuMs);
  still["ui_cpu_ms_median"] = medianOrNull(stillUiCpuMs);
  still["presents_median"] = medianOrNull(stillPresents);
  still["present_cpu_ms_median"] = medianOrNull(stillPresentCpuMs);
  Json views = Json::array();
  for (const StillView& v : stillViews) {
    auto vec = [](const double* xyz) {
      return Json::array({number(xyz[0]), number(xyz[1]), number(xyz[2])});
    };
    Json view;
    view["position"] = vec(v.position);
    view["forward"] = vec(v.forward);
    view["up"] = vec(v.up);
    view["fov_deg"] = number(v.fovDeg);
    views.push_back(std::move(view));
  }
  still["views"] = std::move(views);

  Json idle;
  idle["ui_fps"] = number(idleS > 0 ? idleFrames / idleS : 0.0);
  idle["frames"] = idleFrames;
  idle["seconds"] = number(idleS);

  Json render = Json::object();
  for (const auto& [key, ms] : renderMs) {
    Json entry;
    entry["median"] = number(median(ms));
    entry["frames"] = ms.size();
    render[key] = std::move(entry);
  }

  Json open;
  open["read_s"] = optionalNumber(readDoneAtS);
  open["first_image_s"] = optionalNumber(firstImageAtS);
  open["autopilot_s"] = optionalNumber(autopilotAtS);
  open["loading_ui_fps"] = number(fpsOf(loadingFrameS));
  open["loader"] = loaderLines;

  Json report;
  report["flying"] = std::move(flying);
  report["still"] = std::move(still);
  report["idle"] = std::move(idle);
  report["render_ms"] = std::move(render);
  report["open"] = std::move(open);
  std::ostringstream out;
  writeJson(out, report, 0, 3);
  out << "\n";
  return out.str();
}

}  // namespace corridor::ui
