#pragma once
// The command line of a scene: the flags every subcommand that renders shares, turned into the one
// SceneRequest and opened by the one opener (io/scene/scene_source.h). The camera and render flags
// are in app/view_options.h.
#include <CLI/CLI.hpp>
#include <glm/vec3.hpp>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "app/view_options.h"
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

void addSceneOptions(CLI::App& cmd, SceneOptions& options, bool volumeRequired = false);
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
// Largest built-in phantom (--dims), voxels.
inline constexpr int64_t kMaxPhantomVoxels = int64_t(1) << 27;

// --dims of the phantom: WxHxD, each 1..1024, at most kMaxPhantomVoxels in all.
std::vector<int> parsePhantomDims(const std::string& text);
}  // namespace corridor::app
