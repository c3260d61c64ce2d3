#include "app/scene.h"

#include <cmath>
#include <iostream>
#include <stdexcept>

#include <glm/geometric.hpp>

#include "io/path_file.h"
#include "io/phantom_colon.h"
#include "io/volume_io.h"

namespace corridor::app {

void addSceneOptions(CLI::App& cmd, SceneOptions& o, bool volumeRequired) {
  auto* vol = cmd.add_option("volume", o.volumePath, "Volume file (.mha .mhd .vti .nrrd .nii .nii.gz)");
  auto* ph = cmd.add_option("--phantom", o.phantom, "Built-in volume instead of a file")->check(CLI::IsMember({"colon"}));
  vol->excludes(ph);
  if (volumeRequired) cmd.require_option(1, 0);
  cmd.add_option("--dims", o.phantomDims, "Phantom size WxHxD (extent stays 175x105x200 mm)");
  cmd.add_option("--seed", o.seed, "Phantom noise seed");
  cmd.add_option("--tf", o.tfPath, "Transfer function file: lines of 'HU opacity r g b'");
  cmd.add_option("--path", o.pathFile, "Path file: lines of 'x y z' world mm (default: the phantom's centerline)");
}

void addViewOptions(CLI::App& cmd, ViewOptions& v) {
  cmd.add_option("--camera", v.camera, "Eye position x,y,z in world mm")->delimiter(',')->expected(3);
  cmd.add_option("--look", v.look, "Point looked at x,y,z in world mm")->delimiter(',')->expected(3);
  cmd.add_option("--up", v.up, "Up direction x,y,z")->delimiter(',')->expected(3);
  auto* fov = cmd.add_option("--fov", v.fovDeg, "Perspective vertical field of view, degrees")->check(CLI::Range(0.01, 179.0));
  auto* par = cmd.add_option("--parallel", v.parallelWidthMm, "Parallel projection with this view width in mm")
                  ->check(CLI::PositiveNumber);
  fov->excludes(par);
  cmd.add_option("--size", v.size, "Image size WxH");
  cmd.add_option("--step", v.stepMm, "Ray step in mm (default: half the smallest voxel spacing)")
      ->check(CLI::NonNegativeNumber);
  cmd.add_option("--shade", v.shade, "Gradient shading on|off")->check(CLI::IsMember({"on", "off"}));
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
      throw std::runtime_error("size '" + text + "': each of " + std::to_string(parts) + " fields must be 1.." +
                               std::to_string(maxEach));
    out.push_back(v);
    if (x == std::string::npos) break;
    pos = x + 1;
  }
  if (out.size() != parts) throw std::runtime_error("size '" + text + "' needs " + std::to_string(parts) + " fields");
  return out;
}

Scene loadScene(const SceneOptions& o) {
  Scene s;
  if (!o.phantom.empty() || o.volumePath.empty()) {
    auto d = parseSize(o.phantomDims, 3, 2048);
    ColonPhantomOptions po;
    po.dims = glm::ivec3(d[0], d[1], d[2]);
    po.seed = o.seed;
    ColonPhantom ph = makeColonPhantom(po);
    s.path = ph.centerline;
    s.volume = std::make_shared<Volume>(std::move(ph.volume));
    s.name = "phantom colon " + o.phantomDims;
  } else {
    LoadReport report;
    s.volume = std::make_shared<Volume>(loadVolume(o.volumePath, &report));
    for (const std::string& note : report.notes) std::cerr << "corridor: note: " << o.volumePath << ": " << note << "\n";
    s.name = o.volumePath;
  }
  if (!o.pathFile.empty()) s.path = loadPath(o.pathFile);
  s.tf = o.tfPath.empty() ? TransferFunction::colonoscopyPreset() : TransferFunction::load(o.tfPath);
  return s;
}

Camera cameraOnPath(const std::vector<glm::dvec3>& path, size_t i, glm::dvec3& up, const ViewOptions& view) {
  i = std::min(i, path.size() - 1);
  // Look about 10 mm ahead along the path, so bends turn the view smoothly.
  size_t j = i;
  double ahead = 0;
  while (j + 1 < path.size() && ahead < 10.0) {
    ahead += glm::length(path[j + 1] - path[j]);
    ++j;
  }
  glm::dvec3 fwd = j != i ? path[j] - path[i] : (i > 0 ? path[i] - path[i - 1] : glm::dvec3(0, 0, 1));
  fwd = glm::normalize(fwd);
  glm::dvec3 u = up - glm::dot(up, fwd) * fwd;
  if (glm::length(u) < 1e-6) u = std::abs(fwd.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
  up = glm::normalize(u);
  Camera c = Camera::lookAt(path[i], path[i] + fwd, up);
  if (view.parallelWidthMm > 0) {
    c.projection = Projection::Parallel;
    c.viewWidthMm = view.parallelWidthMm;
  } else {
    c.verticalFovDeg = view.fovDeg;
  }
  return c;
}

Camera cameraFromOptions(const ViewOptions& v, const Scene& scene) {
  glm::dvec3 up = v.up.size() == 3 ? glm::dvec3(v.up[0], v.up[1], v.up[2]) : glm::dvec3(0, 0, 1);
  if (v.camera.size() != 3 || v.look.size() != 3) {
    if (scene.path.size() < 2) throw std::runtime_error("--camera and --look are needed (no path to start on)");
    return cameraOnPath(scene.path, 0, up, v);
  }
  glm::dvec3 eye(v.camera[0], v.camera[1], v.camera[2]), look(v.look[0], v.look[1], v.look[2]);
  if (glm::length(look - eye) == 0) throw std::runtime_error("--camera and --look must differ");
  Camera c = Camera::lookAt(eye, look, up);
  if (v.parallelWidthMm > 0) {
    c.projection = Projection::Parallel;
    c.viewWidthMm = v.parallelWidthMm;
  } else {
    c.verticalFovDeg = v.fovDeg;
  }
  return c;
}

RenderSettings settingsFromOptions(const ViewOptions& v) {
  RenderSettings s;
  auto wh = parseSize(v.size, 2, 16384);
  s.width = wh[0];
  s.height = wh[1];
  s.stepMm = v.stepMm;
  s.shading = v.shade == "on";
  return s;
}

}  // namespace corridor::app
