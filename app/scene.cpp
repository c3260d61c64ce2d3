#include "app/scene.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <glm/geometric.hpp>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "app/cli_validators.h"
#include "io/dicom_series.h"
#include "io/scene/phantom_colon.h"
#include "io/scene/scene_source.h"
#include "io/volume_io.h"

namespace corridor::app {

void addSceneOptions(CLI::App& cmd, SceneOptions& o, bool volumeRequired) {
  auto* vol =
      cmd.add_option("volume", o.request.volumePath,
                     "DICOM series directory or volume file (.mha .mhd .vti .nrrd .nhdr .nii .nii.gz .dcm)");
  auto* ph = cmd.add_option("--phantom", o.phantom, "Built-in volume instead of a file")
                 ->check(CLI::IsMember({"colon"}));
  vol->excludes(ph);
  if (volumeRequired) cmd.require_option(1, 0);
  cmd.add_option("--dims", o.phantomDims, "Phantom size WxHxD (extent stays 175x105x200 mm)")
      ->check(sizeFields(3, 1024));
  cmd.add_option("--seed", o.seed, "Phantom noise seed");
  cmd.add_option("--tf", o.request.tfPath, "Transfer function file: lines of 'HU opacity r g b'");
  cmd.add_option("--path", o.request.pathFile,
                 "Path file: lines of 'x y z' world mm (default: the phantom's centerline)");
  cmd.add_option("--series", o.request.seriesUid,
                 "DICOM SeriesInstanceUID to load (default: the series with most slices)");
  cmd.add_flag("--list-series", o.listSeries, "List the DICOM series in the volume directory and exit");
  cmd.add_flag("--no-cleansing", o.noCleansing,
               "Render the unsubtracted scan (default: tagged fluid, when detected, is cleansed)");
  cmd.add_option("--preset", o.request.preset,
                 "Built-in transfer function when no --tf: colon or bronchus (default: bronchus when the "
                 "lumen reaches the top of the scan, else colon)")
      ->check(CLI::IsMember({"colon", "bronchus"}));
}

std::vector<int> parsePhantomDims(const std::string& text) {
  std::vector<int> d = parseSize(text, 3, 1024);
  if (int64_t(d[0]) * d[1] * d[2] > kMaxPhantomVoxels)
    throw std::runtime_error("--dims '" + text + "': more than " + std::to_string(kMaxPhantomVoxels) +
                             " voxels (512x512x512)");
  return d;
}

void printDicomSeries(const std::string& directory, std::ostream& out) {
  const std::vector<DicomSeriesInfo> series = listDicomSeries(directory);
  out << series.size() << " DICOM series in " << directory << " (largest first; choose with --series UID):\n";
  for (const DicomSeriesInfo& d : series)
    out << "  " << (d.uid.empty() ? "(no SeriesInstanceUID)" : d.uid) << "  " << d.files.size() << " slices "
        << d.columns << "x" << d.rows << " " << (d.modality.empty() ? "?" : d.modality)
        << (d.description.empty() ? "" : "  \"" + d.description + "\"") << "\n";
}

Volume loadVolumeWithNotes(const std::string& path, const std::string& seriesUid) {
  LoadReport report;
  LoadOptions load;
  load.seriesUid = seriesUid;
  Volume vol = loadVolume(path, &report, load);
  for (const std::string& note : report.notes)
    std::cerr << "corridor: note: " << path << ": " << note << "\n";
  return vol;
}

namespace {

// --camera/--look (and --up) when both are given.
std::optional<CameraPose> startPoseFromOptions(const ViewOptions& v) {
  if (v.camera.size() != 3 || v.look.size() != 3) return std::nullopt;
  for (const std::vector<double>* vec : {&v.camera, &v.look, &v.up})
    for (double c : *vec)
      if (!std::isfinite(c)) throw std::runtime_error("--camera, --look and --up need finite numbers");
  const glm::dvec3 eye(v.camera[0], v.camera[1], v.camera[2]), look(v.look[0], v.look[1], v.look[2]);
  if (glm::length(look - eye) == 0) throw std::runtime_error("--camera and --look must differ");
  return CameraPose{eye, look - eye, upFromOptions(v).value_or(glm::dvec3(0, 0, 1))};
}

}  // namespace

SceneRequest sceneRequest(const SceneOptions& o, const ViewOptions* view, bool flight) {
  SceneRequest request = o.request;
  if (!o.phantom.empty() || request.volumePath.empty()) {
    auto d = parsePhantomDims(o.phantomDims);
    request.volumePath.clear();
    request.seriesUid.clear();
    request.phantom.dims = glm::ivec3(d[0], d[1], d[2]);
    request.phantom.seed = o.seed;
  } else if (o.listSeries) {
    printDicomSeries(request.volumePath, std::cout);
    throw CLI::Success();
  }
  request.cleansing = !o.noCleansing;
  request.findPath = flight;
  if (view) {
    request.startPose = startPoseFromOptions(*view);
    request.up = upFromOptions(*view);
    request.lens = lensFromOptions(*view);
  }
  return request;
}

Scene loadScene(const SceneOptions& o, const ViewOptions* view, bool flight) {
  const SceneRequest request = sceneRequest(o, view, flight);
  const bool phantom = request.volumePath.empty();
  const std::string& file = request.volumePath;
  const bool terminal = !phantom && o.showProgress && isatty(fileno(stderr));
  SceneProgress progress;
  if (terminal)
    progress.reading = [file](double f) {
      std::cerr << "\rloading " << file << ": " << int(f * 100) << "%" << std::flush;
    };
  progress.begins = [&](const char* stage, const Scene& scene) {
    if (std::string(stage) == "look" && terminal) std::cerr << "\r\033[K";
    if (std::string(stage) == "path" && request.findPath && CenterlinePath(scene.path).empty())
      std::cerr << "corridor: finding the path (no --path)\n";
  };
  Scene s = openScene(request, progress);
  if (!phantom) {
    const LoadReport& report = s.report;
    for (const std::string& note : report.notes)
      std::cerr << "corridor: note: " << file << ": " << note << "\n";
    if (s.readS > 1.0 || report.format == "DICOM series")
      std::cerr << "corridor: loaded " << file << " (" << report.format << ", " << s.volume->dims.x << "x"
                << s.volume->dims.y << "x" << s.volume->dims.z << ", " << s.volume->spacing.x << "x"
                << s.volume->spacing.y << "x" << s.volume->spacing.z << " mm) in " << s.readS << " s\n";
  }
  if (s.cleansed) {
    std::ostringstream took;
    took << std::fixed << std::setprecision(1) << s.cleansing.seconds;
    std::cerr << "corridor: " << cleansingSummary(s.cleansing) << " in " << took.str() << " s\n";
  } else if (!phantom && request.cleansing) {
    std::cerr << "corridor: note: " << file << ": " << cleansingSummary(s.cleansing) << " (cleansing off)\n";
  }
  if (s.flight) {
    std::cerr << "corridor: path: " << s.flight->rule << std::fixed << std::setprecision(0) << ", "
              << flightPathOf(s).length() << " mm";
    if (s.flight->colon) std::cerr << " (" << landmarkSummary(*s.flight) << ")";
    std::cerr << "\n";
  }
  if (!phantom && !s.tfUserChosen) std::cerr << "corridor: note: " << file << ": " << s.tfNote << "\n";
  for (const std::string& note : s.notes) std::cerr << "corridor: note: " << s.name << ": " << note << "\n";
  return s;
}

}  // namespace corridor::app
