// corridor flythrough: the headless main job. Flies the path and writes one PNG per frame.
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include "app/commands.h"
#include "app/scene.h"
#include "io/png_image.h"
#include "renderer/renderer.h"

namespace corridor::app {

void addFlythroughCommand(CLI::App& app) {
  struct Options {
    SceneOptions scene;
    ViewOptions view;
    int frames = 24;
    std::string mode = "preview", outDir = "out/flythrough";
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("flythrough", "Fly along the path headless, writing PNG frames");
  addSceneOptions(*cmd, o->scene);
  addViewOptions(*cmd, o->view);
  cmd->add_option("--frames", o->frames, "Frames along the whole path")->check(CLI::Range(1, 100000));
  cmd->add_option("--mode", o->mode, "basic | exact | preview")->check(CLI::IsMember({"basic", "exact", "preview"}));
  cmd->add_option("-o,--output", o->outDir, "Output folder");
  cmd->callback([o] {
    Scene scene = loadScene(o->scene);
    if (scene.path.size() < 2) throw std::runtime_error("flythrough needs a path (--path FILE)");
    std::filesystem::create_directories(o->outDir);
    Renderer renderer;
    renderer.setVolume(scene.volume);
    renderer.setTransferFunction(scene.tf);
    RenderSettings settings = boundFrameWork(settingsFromOptions(o->view), renderer, std::cerr);
    parseRenderMode(o->mode, settings.mode);
    Image image;
    FrameStats stats;
    const std::vector<Camera> cameras = camerasAlongPath(scene.path, o->frames, o->view);
    for (int f = 0; f < o->frames; ++f) {
      renderer.render(cameras[size_t(f)], settings, image, stats);
      std::ostringstream name;
      name << o->outDir << "/frame_" << std::setw(4) << std::setfill('0') << f << ".png";
      writePng(name.str(), image);
      std::cout << name.str() << ": " << std::fixed << std::setprecision(1) << stats.ms << " ms, "
                << 100.0 * stats.spaceTraversalShare() << "% rays traversed space\n";
    }
  });
}

}  // namespace corridor::app
