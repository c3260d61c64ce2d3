// corridor flythrough: the headless main job. Flies the path and writes one PNG per frame.
// Where the viewer is built, the flight is the viewer's own: its autopilot (ui/autopilot.h) follows
// the centerline by arc length at --speed mm/s, aiming at the mean of the next 20 mm of path and
// turning with the same time constants, sampled at --frames instants evenly spread over the flight.
// Without the viewer (CORRIDOR_BUILD_VIEWER=OFF) the frames sit on evenly spaced waypoints
// (camerasAlongPath), as before.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include "app/commands.h"
#include "app/scene.h"
#include "io/png_image.h"
#include "renderer/renderer.h"
#ifdef CORRIDOR_HAS_AUTOPILOT
#include "ui/autopilot.h"
#endif

namespace corridor::app {
namespace {

struct FlightFrame {
  Camera camera;
  double arcMm = -1;  // arc length along the path, mm; < 0 where unknown (no autopilot)
};

#ifdef CORRIDOR_HAS_AUTOPILOT
constexpr double kDefaultSpeedMmPerS = ui::AutopilotSettings{}.speedMmPerS;
constexpr double kViewerFrameS = 1.0 / 60.0;  // the pilot's update interval, as in a 60 Hz viewer

// The autopilot's flight over the whole path, forward from its start, at `speedMmPerS`: frame 0 is the
// settled pose at the start, then the frames follow at equal time steps until the path's end. Between
// frames the pilot is updated at 60 Hz, so frame k is the viewer's pose k * dt seconds into the flight
// whatever --frames is.
std::vector<FlightFrame> flight(const std::vector<glm::dvec3>& path, int frames, double speedMmPerS,
                                const ViewOptions& view) {
  ui::Autopilot pilot{ui::CenterlinePath(path)};
  if (pilot.path().empty()) throw std::runtime_error("flythrough needs a path of non-zero length");
  pilot.settings.speedMmPerS = speedMmPerS;
  const glm::dvec3 upHint =
      view.up.size() == 3 ? glm::dvec3(view.up[0], view.up[1], view.up[2]) : glm::dvec3(0, 0, 1);
  const double dt = frames > 1 ? pilot.path().length() / speedMmPerS / double(frames - 1) : 0.0;
  const int substeps = std::max(1, int(std::ceil(dt / kViewerFrameS)));
  const Lens lens = lensFromOptions(view);
  std::vector<FlightFrame> out;
  ui::Pose pose = pilot.poseAt(0.0, +1, upHint);
  pilot.setArcLength(0.0);
  pilot.setPlaying(true);
  for (int f = 0; f < frames; ++f) {
    if (f > 0)  // the viewer's pilot advances once per displayed frame: integrate at that rate
      for (int k = 0; k < substeps; ++k) pose = pilot.update(dt / substeps, pose);
    out.push_back({Camera(pose, lens), pilot.arcLength()});
  }
  return out;
}
#else
constexpr double kDefaultSpeedMmPerS = 15.0;  // unused without the autopilot

std::vector<FlightFrame> flight(const std::vector<glm::dvec3>& path, int frames, double /*speedMmPerS*/,
                                const ViewOptions& view) {
  std::vector<FlightFrame> out;
  for (const Camera& c : camerasAlongPath(path, frames, view)) out.push_back({c, -1.0});
  return out;
}
#endif

}  // namespace

void addFlythroughCommand(CLI::App& app) {
  struct Options {
    SceneOptions scene;
    ViewOptions view;
    int frames = 24;
    double speedMmPerS = kDefaultSpeedMmPerS;
    std::string mode = "preview", outDir = "out/flythrough";
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("flythrough", "Fly along the path headless, writing PNG frames");
  addSceneOptions(*cmd, o->scene);
  addViewOptions(*cmd, o->view);
  cmd->add_option("--frames", o->frames, "Frames along the whole path")->check(CLI::Range(1, 100000));
  cmd->add_option("--speed", o->speedMmPerS,
                  "Autopilot speed, mm/s, as in the viewer: sets how far the view lags on bends")
      ->check(CLI::Range(0.1, 10000.0));
  cmd->add_option("--mode", o->mode, "basic | exact | preview")
      ->check(CLI::IsMember({"basic", "exact", "preview"}));
  cmd->add_option("-o,--output", o->outDir, "Output folder");
  cmd->callback([o] {
    Scene scene = loadScene(o->scene);
    if (scene.path.size() < 2) throw std::runtime_error("flythrough needs a path (--path FILE)");
    const std::vector<FlightFrame> frames = flight(scene.path, o->frames, o->speedMmPerS, o->view);
    std::filesystem::create_directories(o->outDir);
    Renderer renderer;
    renderer.setVolume(scene.volume);
    renderer.setTransferFunction(scene.tf);
    RenderSettings settings = boundFrameWork(settingsFromOptions(o->view), renderer, std::cerr);
    parseRenderMode(o->mode, settings.mode);
    Image image;
    FrameStats stats;
    for (size_t f = 0; f < frames.size(); ++f) {
      renderer.render(frames[f].camera, settings, image, stats);
      std::ostringstream name;
      name << o->outDir << "/frame_" << std::setw(4) << std::setfill('0') << f << ".png";
      writePng(name.str(), image);
      std::cout << name.str() << ": " << std::fixed << std::setprecision(1) << stats.ms << " ms, "
                << 100.0 * stats.spaceTraversalShare() << "% rays traversed space";
      if (frames[f].arcMm >= 0) std::cout << ", " << frames[f].arcMm << " mm along the path";
      std::cout << '\n';
    }
  });
}

}  // namespace corridor::app
