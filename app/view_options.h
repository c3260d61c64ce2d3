#pragma once
// The camera and render flags shared by render, bench, flythrough and view (ViewOptions), and what
// they become: the lens, the render settings, the flights' cameras through the one follower
// (io/scene/centerline_follower.h), the bounds on one frame's work; and the size parser and mm format
// every command uses.
#include <CLI/CLI.hpp>
#include <glm/vec3.hpp>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "io/scene/centerline_follower.h"
#include "io/volume_header.h"
#include "renderer/camera.h"
#include "renderer/render_settings.h"
#include "renderer/renderer.h"

namespace corridor::app {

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

void addViewOptions(CLI::App& cmd, ViewOptions& options);
// "x,y,z" in mm with one decimal, for command output.
std::string formatMm(const glm::dvec3& p);
// Work bounds of one frame: a ray through the whole volume takes at most kMaxSamplesPerRay samples,
// a frame at most kMaxFrameSamples (about a minute on two cores without early termination).
inline constexpr double kMaxSamplesPerRay = kMaxRaySamples;
inline constexpr double kMaxFrameSamples = 68719476736.0;  // 2^36
// Parses "WxH" or "WxHxD"; throws std::runtime_error on malformed or out-of-range sizes.
std::vector<int> parseSize(const std::string& text, size_t parts, int maxEach);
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
