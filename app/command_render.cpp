// corridor render (VOLUME | --phantom colon) --camera .. --look .. --mode basic|exact|preview -o out.png
#include <fstream>
#include <iostream>
#include <memory>

#include "app/cli_validators.h"
#include "app/commands.h"
#include "app/frame_report.h"
#include "app/scene.h"
#include "io/durable_file.h"
#include "io/png_image.h"
#include "renderer/renderer.h"

namespace corridor::app {

void addRenderCommand(CLI::App& app) {
  struct Options {
    SceneOptions scene;
    ViewOptions view;
    std::string mode = "preview", output, statsPath;
    int threads = 0, repeat = 1;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("render", "Render one frame to a PNG");
  addSceneOptions(*cmd, o->scene);
  addViewOptions(*cmd, o->view);
  cmd->add_option("--mode", o->mode, "basic | exact | preview | oracle")
      ->check(CLI::IsMember({"basic", "exact", "preview", "oracle"}));
  cmd->add_option("-o,--output", o->output, "Output PNG")->required();
  cmd->add_option("--stats", o->statsPath, "Write the frame statistics as JSON");
  cmd->add_option("--threads", o->threads, "Worker threads (0 = all)")->check(threadCount());
  cmd->add_option("--repeat", o->repeat,
                  "Render the frame this many times (for profiling); the last is reported")
      ->check(CLI::Range(1, 100000));
  cmd->callback([o] {
    RenderSettings settings = settingsFromOptions(o->view);  // refuse absurd sizes before loading
    Scene scene = loadScene(o->scene, &o->view);
    Renderer renderer;
    renderer.setVolume(scene.volume);
    renderer.setTransferFunction(scene.tf);
    settings = boundFrameWork(settings, renderer, std::cerr);
    const Camera camera = scene.startCamera;  // --camera/--look, else the start rule
    settings.threads = o->threads;
    parseRenderMode(o->mode, settings.mode);
    Image image;
    FrameStats stats;
    for (int r = 0; r < o->repeat; ++r) {
      if (settings.mode == RenderMode::Oracle)
        renderer.renderOracle(camera, settings, image, stats);
      else
        renderer.render(camera, settings, image, stats);
    }
    writePng(o->output, image);
    std::cout << o->mode << " " << settings.width << "x" << settings.height << ": " << stats.ms << " ms, "
              << stats.samplesPerRay() << " samples/ray, " << 100.0 * stats.spaceTraversalShare()
              << "% rays traversed space, " << stats.cellsProjected << " cells projected, enlargement "
              << stats.enlargementFactor << " -> " << o->output << "\n";
    if (!o->statsPath.empty()) {
      writeFileDurably(o->statsPath, statsToJson(stats).dump(2) + "\n");
    }
  });
}

}  // namespace corridor::app
