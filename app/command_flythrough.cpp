// corridor flythrough: the headless main job. Flies the path and writes one PNG per frame.
// The flight is the viewer's own, with or without the viewer built: the scene module's centerline
// follower (io/scene/centerline_follower.h, the viewer's autopilot) follows the path by arc length at
// --speed mm/s, aiming at the mean of the next 20 mm of path and turning with the same time
// constants, sampled at --frames instants evenly spread over the flight.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include "app/cli_validators.h"
#include "app/commands.h"
#include "app/scene.h"
#include "io/durable_file.h"
#include "io/png_image.h"
#include "io/scene/centerline_follower.h"
#include "renderer/renderer.h"

namespace corridor::app {
namespace {

struct FlightFrame {
  Camera camera;
  double arcMm = 0;     // arc length along the path, mm
  double jumpedMm = 0;  // gaps jumped since the frame before, mm
};

// The scene module's flight (flightPoses): frame 0 is the start pose on the path, then the frames
// follow at equal time steps until the path's end, the follower updated at 60 Hz in between.
std::vector<FlightFrame> flight(const CenterlinePath& path, int frames, double speedMmPerS,
                                const ViewOptions& view) {
  if (path.empty()) throw std::runtime_error("flythrough needs a path of non-zero length");
  const Lens lens = lensFromOptions(view);
  std::vector<FlightFrame> out;
  for (const FlightPose& f : flightPoses(path, frames, speedMmPerS, upFromOptions(view)))
    out.push_back({Camera(f.pose, lens), f.arcMm, f.jumpedMm});
  return out;
}

}  // namespace

void addFlythroughCommand(CLI::App& app) {
  struct Options {
    SceneOptions scene;
    ViewOptions view;
    int frames = 24;
    double speedMmPerS = FollowerSettings{}.speedMmPerS;
    std::string mode = "preview", outDir = "out/flythrough";
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("flythrough", "Fly along the path headless, writing PNG frames");
  addSceneOptions(*cmd, o->scene);
  addViewOptions(*cmd, o->view);
  cmd->add_option("--frames", o->frames, "Frames along the whole path")->check(CLI::Range(1, 100000));
  cmd->add_option("--speed", o->speedMmPerS,
                  "Autopilot speed, mm/s, as in the viewer: sets how far the view lags on bends")
      ->check(finiteIn(0.1, 10000.0));
  cmd->add_option("--mode", o->mode, "basic | exact | preview")
      ->check(CLI::IsMember({"basic", "exact", "preview"}));
  cmd->add_option("-o,--output", o->outDir, "Output folder");
  cmd->callback([o] {
    Scene scene = loadScene(o->scene, nullptr, /*flight=*/true);  // a scan without --path: the whole colon
    if (scene.path.size() < 2) throw std::runtime_error("flythrough needs a path (--path FILE)");
    const std::vector<FlightFrame> frames = flight(flightPathOf(scene), o->frames, o->speedMmPerS, o->view);
    makeDirectories(o->outDir);
    Renderer renderer;
    renderer.setVolume(scene.volume);
    renderer.setTransferFunction(scene.tf);
    RenderSettings settings = boundFrameWork(settingsFromOptions(o->view), renderer, std::cerr);
    parseRenderMode(o->mode, settings.mode);
    Image image;
    FrameStats stats;
    for (size_t f = 0; f < frames.size(); ++f) {
      if (frames[f].jumpedMm > 0)
        std::cerr << "corridor: note: jumped a gap of " << std::fixed << std::setprecision(1)
                  << frames[f].jumpedMm << " mm (collapsed or fluid-filled, not flown) before frame " << f
                  << "\n";
      renderer.render(frames[f].camera, settings, image, stats);
      std::ostringstream name;
      name << o->outDir << "/frame_" << std::setw(4) << std::setfill('0') << f << ".png";
      writePng(name.str(), image);
      std::cout << name.str() << ": " << std::fixed << std::setprecision(1) << stats.ms << " ms, "
                << 100.0 * stats.spaceTraversalShare() << "% rays traversed space";
      std::cout << ", " << frames[f].arcMm << " mm along the path";
      std::cout << '\n';
    }
  });
}

}  // namespace corridor::app
