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
  cmd.add_option("--dims", o.phantomDims, "Phantom size WxHxD (extent stays 175x105x200 mm)");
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

void addViewOptions(CLI::App& cmd, ViewOptions& v) {
  cmd.add_option("--camera", v.camera, "Eye position x,y,z in world mm")
      ->delimiter(',')
      ->expected(3)
      ->check(finiteCoordinate());
  cmd.add_option("--look", v.look, "Point looked at x,y,z in world mm")
      ->delimiter(',')
      ->expected(3)
      ->check(finiteCoordinate());
  cmd.add_option("--up", v.up, "Up direction x,y,z")->delimiter(',')->expected(3)->check(finiteCoordinate());
  auto* fov = cmd.add_option("--fov", v.fovDeg, "Perspective vertical field of view, degrees")
                  ->check(finiteIn(0.01, 179.0));
  auto* par =
      cmd.add_option("--parallel", v.parallelWidthMm, "Parallel projection with this view width in mm")
          ->check(finiteIn(1e-3, 1e5));
  fov->excludes(par);
  cmd.add_option("--size", v.size, "Image size WxH");
  cmd.add_option("--step", v.stepMm, "Ray step in mm (default: half the smallest voxel spacing)")
      ->check(finiteIn(0.0, 1e4));
  cmd.add_option("--shade", v.shade, "Gradient shading on|off")->check(CLI::IsMember({"on", "off"}));
  cmd.add_option("--bricks", v.bricks, "Kernels read the samples from 8^3-cell bricks on|off (same image)")
      ->check(CLI::IsMember({"on", "off"}));
  cmd.add_option(
         "--kernel-choice", v.kernelChoice,
         "Skipping modes integrate each group of 16 rays with basic where that takes less work on|off "
         "(same image)")
      ->check(CLI::IsMember({"on", "off"}));
  cmd.add_option("--tile", v.tileSize,
                 "Image tile size in pixels (threads take tiles; footprints clip to them)")
      ->check(CLI::Range(8, 4096));
  cmd.add_option("--cutoff", v.opacityCutoff,
                 "Early ray termination: stop once accumulated opacity reaches this")
      ->check(finiteIn(0.01, 1.0));
  cmd.add_option("--block", v.blockCells,
                 "Preview: edge in cells of the block projected per searching ray (1, 3, 5, 7)")
      ->check(CLI::IsMember({1, 3, 5, 7}));
  cmd.add_option("--guard", v.guardVoxels,
                 "Preview: footprint rays start this many voxels before their block")
      ->check(finiteIn(0.0, 8.0));
}

std::vector<int> parsePhantomDims(const std::string& text) {
  std::vector<int> d = parseSize(text, 3, 1024);
  if (int64_t(d[0]) * d[1] * d[2] > kMaxPhantomVoxels)
    throw std::runtime_error("--dims '" + text + "': more than " + std::to_string(kMaxPhantomVoxels) +
                             " voxels (512x512x512)");
  return d;
}

std::vector<int> parseSize(const std::string& text, size_t parts, int maxEach) {
  std::vector<int> out;
  size_t pos = 0;
  while (pos <= text.size()) {
    size_t x = text.find('x', pos);
    std::string field = text.substr(pos, x == std::string::npos ? std::string::npos : x - pos);
    size_t used = 0;
    int v = 0;
    try {
      v = std::stoi(field, &used);
    } catch (...) {
      used = 0;
    }
    if (field.empty() || used != field.size() || v < 1 || v > maxEach)
      throw std::runtime_error("size '" + text + "': each of " + std::to_string(parts) +
                               " fields must be 1.." + std::to_string(maxEach));
    out.push_back(v);
    if (x == std::string::npos) break;
    pos = x + 1;
  }
  if (out.size() != parts)
    throw std::runtime_error("size '" + text + "' needs " + std::to_string(parts) + " fields");
  return out;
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

std::string formatMm(const glm::dvec3& p) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(1) << p.x << "," << p.y << "," << p.z;
  return s.str();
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

std::vector<Camera> flightCameras(const CenterlinePath& path, int frames, const ViewOptions& view,
                                  double speedMmPerS) {
  const Lens lens = lensFromOptions(view);
  std::vector<Camera> cameras;
  for (const FlightPose& f : flightPoses(path, frames, speedMmPerS, upFromOptions(view)))
    cameras.emplace_back(f.pose, lens);
  return cameras;
}

std::vector<Camera> settledCameras(const CenterlinePath& path, const std::vector<double>& arcsMm,
                                   const ViewOptions& view) {
  const Lens lens = lensFromOptions(view);
  std::vector<Camera> cameras;
  for (const CameraPose& pose : settledPosesAt(path, arcsMm, upFromOptions(view)))
    cameras.emplace_back(pose, lens);
  return cameras;
}

std::optional<glm::dvec3> upFromOptions(const ViewOptions& v) {
  if (v.up.size() != 3) return std::nullopt;
  return glm::dvec3(v.up[0], v.up[1], v.up[2]);
}

Lens lensFromOptions(const ViewOptions& view) {
  Lens lens;
  if (view.parallelWidthMm > 0) {
    lens.projection = Projection::Parallel;
    lens.viewWidthMm = view.parallelWidthMm;
  } else {
    lens.projection = Projection::Perspective;
    lens.verticalFovDeg = view.fovDeg;
  }
  return lens;
}

RenderSettings boundFrameWork(RenderSettings settings, const Renderer& renderer, std::ostream& notes) {
  const Volume* vol = renderer.volume();
  if (!vol) return settings;
  const glm::dvec3 extent = glm::dvec3(glm::max(vol->dims - 1, glm::ivec3(1))) * vol->spacing;
  const double longestRayMm = glm::length(extent);
  const double step = renderer.effectiveStepMm(settings);
  const double pixels = double(settings.width) * double(settings.height);
  const double needed = std::max(longestRayMm / kMaxSamplesPerRay, longestRayMm * pixels / kMaxFrameSamples);
  if (step >= needed) return settings;
  settings.stepMm = needed;
  notes << "corridor: note: ray step " << step << " mm coarsened to " << needed << " mm: rays up to "
        << longestRayMm << " mm long over " << settings.width << "x" << settings.height
        << " pixels would exceed the work bound (" << kMaxSamplesPerRay << " samples per ray, "
        << kMaxFrameSamples << " per frame)\n";
  return settings;
}

RenderSettings settingsFromOptions(const ViewOptions& v) {
  RenderSettings s;
  auto wh = parseSize(v.size, 2, 8192);
  if (double(wh[0]) * wh[1] > 32.0 * 1024 * 1024)
    throw std::runtime_error("size '" + v.size + "': more than 32 megapixels");
  s.width = wh[0];
  s.height = wh[1];
  s.stepMm = v.stepMm;
  s.shading = v.shade == "on";
  if (!v.bricks.empty()) s.brickedSamples = v.bricks == "on";
  if (!v.kernelChoice.empty()) s.kernelChoice = v.kernelChoice == "on";
  s.tileSize = v.tileSize;
  s.opacityCutoff = v.opacityCutoff;
  s.corridor.blockCells = v.blockCells;
  s.corridor.guardVoxels = v.guardVoxels;
  return s;
}

}  // namespace corridor::app
