#include "app/view_options.h"

#include <cmath>
#include <glm/geometric.hpp>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "app/cli_validators.h"

namespace corridor::app {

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
  cmd.add_option("--size", v.size, "Image size WxH")->check(sizeFields(2, 8192));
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

std::string formatMm(const glm::dvec3& p) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(1) << p.x << "," << p.y << "," << p.z;
  return s.str();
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
