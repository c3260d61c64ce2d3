#pragma once
// The command line of a scene: the flags every subcommand that renders shares, turned into the one
// SceneRequest and opened by the one opener (io/scene/scene_source.h); the camera and render options
// shared by render, bench and view.
#include <CLI/CLI.hpp>
#include <glm/vec3.hpp>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "io/lumen/electronic_cleansing.h"
#include "io/scene/centerline_follower.h"
#include "io/scene/flight_path.h"
#include "io/scene/phantom_colon.h"
#include "io/scene/scan_start.h"
#include "io/scene/scene_source.h"
#include "io/volume_header.h"
#include "renderer/camera.h"
#include "renderer/render_settings.h"
#include "renderer/renderer.h"
#include "renderer/transfer_function.h"
#include "renderer/volume.h"

namespace corridor::app {

// The scene flags of a command: most fill the one SceneRequest (io/scene/scene_source.h) directly; the
// rest are command-line text turned into it by sceneRequest.
struct SceneOptions {
  SceneRequest request;
  std::string phantom;  // "colon"
  std::string phantomDims = "250x150x200";
  uint64_t seed = 1;
  bool listSeries = false;   // print the directory's DICOM series and stop
  bool showProgress = true;  // loading progress on stderr when it is a terminal
  bool noCleansing = false;  // --no-cleansing: render the unsubtracted scan even when it has tagging
};

struct ViewOptions {
  std::vector<double> camera, look, up;
  double fovDeg = kFlightFovDeg;  // the flights' default (io/scene/centerline_follower.h)
  double parallelWidthMm = 0.0;   // > 0 selects parallel projection
  std::string size = "256x256";
  double stepMm = 0.0;
  std::string shade = "on";
  std::string bricks;        // "on" | "off"; empty: RenderSettings::brickedSamples' default
  std::string kernelChoice;  // "on" | "off"; empty: RenderSettings::kernelChoice's default
  int tileSize = 64;
  double opacityCutoff = 0.98;
  int blockCells = CorridorSettings{}.blockCells;       // preview: edge of the projected block, in cells
  double guardVoxels = CorridorSettings{}.guardVoxels;  // preview: footprint rays start this much earlier
};

void addSceneOptions(CLI::App& cmd, SceneOptions& options, bool volumeRequired = false);
void addViewOptions(CLI::App& cmd, ViewOptions& options);
// The request of the flags: the phantom's size and seed, cleansing, and from `view` (when given) the
// user's camera (--camera/--look), --up and the lens. With listSeries set, prints the DICOM series and
// throws CLI::Success. flight: the scene is flown (findPath: a scan without --path gets the path every
// flight takes).
SceneRequest sceneRequest(const SceneOptions& options, const ViewOptions* view, bool flight);
// Opens the scene by the one opener (openScene, every stage), with progress on stderr when it is a
// terminal and, on stderr, the loader's notes, the transfer function's reason, the cleansing and the
// path found (and what a later stage changed).
Scene loadScene(const SceneOptions& options, const ViewOptions* view = nullptr, bool flight = false);
// The scene's path with its gaps, as the flight follows it.
inline CenterlinePath flightPathOf(const Scene& scene) {
  return CenterlinePath(scene.path, scene.pathGaps);
}
void printDicomSeries(const std::string& directory, std::ostream& out);
// Loads one volume file or DICOM directory (seriesUid empty: the largest series), printing the
// loader's notes as `corridor: note: <path>: ...` lines on stderr. For commands that need no scene.
Volume loadVolumeWithNotes(const std::string& path, const std::string& seriesUid);
// "x,y,z" in mm with one decimal, for command output.
std::string formatMm(const glm::dvec3& p);
// Work bounds of one frame: a ray through the whole volume takes at most kMaxSamplesPerRay samples,
// a frame at most kMaxFrameSamples (about a minute on two cores without early termination).
inline constexpr double kMaxSamplesPerRay = kMaxRaySamples;
inline constexpr double kMaxFrameSamples = 68719476736.0;  // 2^36
// Largest built-in phantom (--dims), voxels.
inline constexpr int64_t kMaxPhantomVoxels = int64_t(1) << 27;

// Parses "WxH" or "WxHxD"; throws std::runtime_error on malformed or out-of-range sizes.
std::vector<int> parseSize(const std::string& text, size_t parts, int maxEach);
// --dims of the phantom: WxHxD, each 1..1024, at most kMaxPhantomVoxels in all.
std::vector<int> parsePhantomDims(const std::string& text);
// The settings with the step coarsened (and a note on `notes`) when the renderer's step for them
// would take more samples than the work bounds above; unchanged otherwise.
RenderSettings boundFrameWork(RenderSettings settings, const Renderer& renderer, std::ostream& notes);
// The flight every command shares (flightPoses: the viewer's autopilot at speedMmPerS, `frames`
// poses at equal time steps from the path's start to its end), through the options' lens and --up.
std::vector<Camera> flightCameras(const CenterlinePath& path, int frames, const ViewOptions& view,
                                  double speedMmPerS = FollowerSettings{}.speedMmPerS);
// The follower's settled views (settledPosesAt) at these arc lengths, through the options' lens and --up.
std::vector<Camera> settledCameras(const CenterlinePath& path, const std::vector<double>& arcsMm,
                                   const ViewOptions& view);
// --up, when given.
std::optional<glm::dvec3> upFromOptions(const ViewOptions& view);
// The projection and its field of view (or parallel width) from the options.
Lens lensFromOptions(const ViewOptions& view);
RenderSettings settingsFromOptions(const ViewOptions& view);

}  // namespace corridor::app
