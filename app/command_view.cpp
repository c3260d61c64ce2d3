// corridor view [VOLUME]: the interactive viewer (GLFW window). corridor screenshot: the same window
// frame drawn offscreen through OSMesa, with no display, for tests and documentation.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <mutex>
#include <string>

#include "app/cli_validators.h"
#include "app/command_line.h"
#include "app/commands.h"
#include "app/scene.h"
#include "io/durable_file.h"
#include "ui/viewer_app.h"
#include "ui/viewer_keys.h"
#include "ui/viewer_run.h"

namespace corridor::app {

namespace {

struct ViewerCommandOptions {
  SceneOptions scene;
  ViewOptions view;
  std::string window = "1024x768";
  double renderScale = 1.0;
  double movingScale = 0;
  double targetPicturesPerS = 30;
  std::string mode = "auto";
  int delayMs = int(std::lround(ui::AutoModeSwitch().delayS * 1000));  // the viewer's default
  bool flightPrediction = false;
  bool noPanelCache = false;
  int tilePresentMs = 250;
  int refineFlight = 0;
  std::string flightMethods = "full";
  int reuseMaxAge = 4;
  std::string scriptPath;
  double seconds = 0;
  std::string grabPath;
  bool report = false;
  std::string jsonPath;
  std::string dumpFlightDir;  // with --report: the scored flight pictures, references and poses
  bool autopilot = false;
  bool noPanel = false;
  bool imageOnly = false;
  bool freezeTimings = false;
  int threads = 0;
  bool reading = false;     // slices, picking, findings, coverage (ui/reading_view.h)
  bool noReading = false;   // the fly-through layout even for a scan file
  std::string sessionPath;  // implies reading
  std::string autosave;     // on | off; default on in the window, off headless
};

void addViewerOptions(CLI::App& cmd, ViewerCommandOptions& o, bool headless) {
  addSceneOptions(cmd, o.scene);
  addViewOptions(cmd, o.view);
  cmd.add_option("--window", o.window, "Window size WxH in pixels")->check(sizeFields(2, 8192));
  cmd.add_option("--render-scale", o.renderScale,
                 "Still frame size as a fraction of the window (--size overrides)")
      ->check(finiteIn(0.05, 2.0));
  cmd.add_option("--moving-scale", o.movingScale,
                 "Flight frames at this fraction of the still's size (default: the frame budget chooses)")
      ->check(finiteIn(0.05, 1.0));
  cmd.add_option("--pictures-per-s", o.targetPicturesPerS,
                 "Frame budget: new pictures per second while flying")
      ->check(finiteIn(1.0, 240.0));
  cmd.add_option("--mode", o.mode, "auto | preview | exact | basic")
      ->check(CLI::IsMember({"auto", "preview", "exact", "basic"}));
  cmd.add_option("--delay-ms", o.delayMs, "Stillness before the full-resolution still frame")
      ->check(CLI::Range(0, 10000));
  cmd.add_flag("--flight-prediction", o.flightPrediction,
               "Render the next flight picture ahead, while the window draws the last (docs/viewer.md)");
  cmd.add_flag("--no-panel-cache", o.noPanelCache,
               "Draw the panel into every window frame (not from its cached texture while flying)");
  cmd.add_option(
         "--tile-present-ms", o.tilePresentMs,
         "A progressive still's new tiles reach the window at most this often (each present takes CPU "
         "from the still)")
      ->check(CLI::Range(0, 10000));
  cmd.add_option("--refine-flight", o.refineFlight,
                 "Preview flight pictures refined where neighbouring colours differ by more than this "
                 "(0..255; 0 = cast in full; docs/flight_quality.md)")
      ->check(CLI::Range(0, 255));
  cmd.add_option("--flight-methods", o.flightMethods,
                 "Comma-separated flight methods the frame budget chooses among by measured error per ms: "
                 "full, refined, reprojected (docs/flight_quality.md)")
      ->check([](const std::string& text) {
        std::vector<ui::FlightMethod> m;
        return ui::parseFlightMethods(text, m) ? std::string()
                                               : "expected full, refined or reprojected, comma-separated";
      });
  cmd.add_option("--reuse-age", o.reuseMaxAge,
                 "Reprojected flight pictures: a reused pixel is at most this many pictures past its cast")
      ->check(CLI::Range(1, 64));
  cmd.add_option("--script", o.scriptPath, "Replay key/mouse events from this file (see docs/viewer.md)");
  cmd.add_option("--seconds", o.seconds,
                 headless ? "Virtual seconds to run (default: the script's length)"
                          : "Close the window after this many seconds")
      ->check(finiteIn(0.0, kMaxRunSeconds));
  cmd.add_option("--grab", o.grabPath, "Write the last window frame to this PNG");
  cmd.add_flag("--autopilot", o.autopilot, "Start with the autopilot playing");
  cmd.add_flag("--no-panel", o.noPanel, "Hide the ImGui panel (Tab toggles it)");
  cmd.add_option("--threads", o.threads, "Render threads (0 = all)")->check(threadCount());
  auto* reading = cmd.add_flag("--reading", o.reading,
                               "Reading layout: slices beside the 3-D view, picking, findings, coverage "
                               "(the default for a scan file; the built-in phantom opens without it)");
  auto* noReading = cmd.add_flag("--no-reading", o.noReading, "Fly-through layout only, also for a scan file")
                        ->excludes(reading);
  auto* session =
      cmd.add_option("--session", o.sessionPath,
                     "Reading session JSON: restored when it exists, written by Save (implies --reading)");
  noReading->excludes(session);
  cmd.add_option("--autosave", o.autosave,
                 "on | off: write the reading to $XDG_STATE_HOME/corridor/ (else ~/.local/state/corridor/) "
                 "after every change, named for the scan (default: on in the window, off headless)")
      ->check(CLI::IsMember({"on", "off"}));
  if (headless) {
    cmd.add_flag("--image-only", o.imageOnly, "Write the rendered image instead of the composed window");
    cmd.add_flag("--freeze-timings", o.freezeTimings, "Panel shows no wall-clock numbers (stable baselines)");
  } else {
    cmd.add_flag("--report", o.report,
                 "Print pictures/s, UI fps, render times and stop-to-sharp latency at exit");
    cmd.add_option("--json", o.jsonPath, "With --report: also write the numbers to this JSON file");
    cmd.add_option(
        "--dump-flight", o.dumpFlightDir,
        "With --report: write each scored flight picture as shown, its exact reference (PNG) and its "
        "pose (DIR/flight.jsonl)");
  }
}

ui::ViewMode parseViewMode(const std::string& text) {
  return ui::viewModeNamed(text).value_or(ui::ViewMode::Auto);
}

// Loading progress on stderr when it is a terminal, one percentage per change, on the loading thread.
std::function<void(const ui::LoadProgressState&)> terminalLoadProgress() {
  if (!isatty(fileno(stderr))) return {};
  auto last = std::make_shared<int>(-1);
  return [last](const ui::LoadProgressState& p) {
    int percent = int(100 * p.fraction);
    if (percent == *last) return;
    *last = percent;
    std::fprintf(stderr, "\rcorridor: loading: %-11s %3d%%%s", p.stage.c_str(), percent,
                 percent >= 100 ? "\n" : "");
    std::fflush(stderr);
  };
}

struct PreparedViewer {
  std::unique_ptr<ui::ViewerApp> app;
  ui::RunOptions run;
};

PreparedViewer prepare(const ViewerCommandOptions& o, CLI::App& cmd, bool headless) {
  PreparedViewer p;
  auto window = parseSize(o.window, 2, 8192);
  p.run.windowWidth = window[0];
  p.run.windowHeight = window[1];
  if (!o.scriptPath.empty()) p.run.script = ui::loadEventScript(o.scriptPath);
  p.run.seconds = o.seconds;
  if (headless) {
    // Every virtual second is 30 rendered frames: bounded, so one late event cannot run for hours.
    if (o.seconds > kMaxHeadlessSeconds)
      throw std::runtime_error("--seconds: " + std::to_string(int(o.seconds)) +
                               " virtual seconds; headless runs are bounded to " +
                               std::to_string(int(kMaxHeadlessSeconds)) + " s");
    if (!p.run.script.empty() && p.run.script.back().timeS > kMaxHeadlessSeconds)
      throw std::runtime_error(
          o.scriptPath + ": an event at " + std::to_string(int(p.run.script.back().timeS)) +
          " s; headless runs are bounded to " + std::to_string(int(kMaxHeadlessSeconds)) + " s");
  }
  p.run.grabPath = o.grabPath;
  p.run.grabWithPanel = !o.imageOnly;
  // The scan file or the built-in phantom is opened on the loader thread by the one opener's stages
  // while the window already draws (--list-series prints and stops here).
  SceneRequest request = sceneRequest(o.scene, &o.view, /*flight=*/true);
  const bool scanFile = !request.volumePath.empty();
  ui::ViewerConfig config;
  config.loadDefaults.lens = request.lens;
  config.loadEcho = terminalLoadProgress();
  // Headless, a failed first load ends the command with the same line as its error, so it is not
  // printed twice.
  config.loadFinished = [headless](const std::string& line) {
    if (headless && line.rfind("error: ", 0) == 0) return;
    std::cerr << "corridor: " << line << "\n";
  };
  config.mode = parseViewMode(o.mode);
  config.autoDelayS = o.delayMs / 1000.0;
  config.renderScale = o.renderScale;
  config.movingScale = o.movingScale;
  // Headless screenshots are deterministic: flight frames at a fixed half scale unless given, since
  // the frame budget's choice follows the wall clock.
  if (headless && !cmd.count("--moving-scale")) config.movingScale = 0.5;
  config.budget.targetPicturesPerS = o.targetPicturesPerS;
  config.render = settingsFromOptions(o.view);
  config.render.threads = o.threads;
  if (cmd.count("--size")) {
    config.renderWidth = config.render.width;
    config.renderHeight = config.render.height;
  }
  config.showPanel = !o.noPanel;
  config.synchronous = headless;
  config.predictFlight = o.flightPrediction;
  config.cachePanel = !o.noPanelCache;
  config.stillTilePresentIntervalS = o.tilePresentMs / 1000.0;
  config.flightRefineThreshold = o.refineFlight;
  ui::parseFlightMethods(o.flightMethods, config.budget.methods);
  config.budget.reuseMaxAge = o.reuseMaxAge;
  config.freezeTimings = o.freezeTimings;
  config.autopilotPlaying = o.autopilot;
  // A scan is opened to be read: slices beside the 3-D view, as on a reading workstation. The built-in
  // phantom is the renderer's demo and opens fly-through only (docs/viewer.md, "Reading a scan").
  config.reading = o.reading || !o.sessionPath.empty() || (scanFile && !o.noReading);
  config.readingOptions.sessionPath = o.sessionPath;
  config.readingOptions.transferFile = request.tfPath;
  // Screenshots leave no files behind unless asked to; they cannot answer the viewer's questions.
  if (o.autosave == "off" || (headless && o.autosave.empty())) config.readingOptions.autosavePath.clear();
  config.readingOptions.canAsk = !headless;
  if (o.report) config.flightPictureSample = 24;  // scored after the run (flying.psnr_db_median)
  p.app = std::make_unique<ui::ViewerApp>(ui::ViewerScene{}, config);
  p.app->startLoading(std::move(request));
  return p;
}

// The keys table of the viewer's help window, as `corridor view --help` prints it below the options.
std::string viewerKeysText() {
  std::string text = "Keys and mouse in the viewer (F1 or ? shows them in the window):\n";
  for (const auto& row : ui::kViewerKeys) {
    std::string key = row[0];
    key.resize(std::max<size_t>(key.size() + 2, 30), ' ');
    text += "  " + key + row[1] + "\n";
  }
  return text;
}

}  // namespace

void addViewCommand(CLI::App& app) {
  auto o = std::make_shared<ViewerCommandOptions>();
  CLI::App* cmd = app.add_subcommand("view", "Fly through a volume (default: the built-in synthetic colon)");
  addViewerOptions(*cmd, *o, false);
  cmd->footer(viewerKeysText());
  cmd->callback([o, cmd] {
    if (!o->jsonPath.empty() && !o->report) throw std::runtime_error("--json: needs --report");
    PreparedViewer p = prepare(*o, *cmd, false);
    if (!o->dumpFlightDir.empty() && !o->report) throw std::runtime_error("--dump-flight: needs --report");
    ui::runWindow(*p.app, p.run);
    if (o->report && p.app->scene().volume) {
      // What the reader saw while flying: each sampled flight picture against the exact frame of its pose
      // at the view's full size, rendered now on the viewer's own render worker.
      ui::RenderWorker& worker = p.app->worker();
      auto renderExact = [&worker](const ui::FrameRequest& request) {
        worker.submit(request);
        worker.waitIdle();
        ui::FinishedFrame f = worker.latest();
        return f.request.sameImageAs(request) ? f.image : nullptr;
      };
      for (const ui::FlightPictureScore& s :
           ui::scoreFlightPictures(p.app->flightPictures().pictures(), renderExact, o->dumpFlightDir))
        p.app->report().flyingPsnrDb.push_back(std::min(s.psnrDb, 99.0));  // 99: equal pictures
    }
    if (o->report) std::cout << p.app->report().summary();
    if (!o->jsonPath.empty()) {
      writeFileDurably(o->jsonPath, p.app->report().json());
    }
    // The scan named on the command line could not be opened: its error line is already on stderr
    // (printed while the window was open); scripts see the failure in the exit status.
    if (!p.app->scene().volume && !p.app->lastLoadError().empty()) throw ReportedFailure();
  });
}

void addScreenshotCommand(CLI::App& app) {
  auto o = std::make_shared<ViewerCommandOptions>();
  o->window = "640x480";
  CLI::App* cmd = app.add_subcommand(
      "screenshot", "Draw the viewer's window frame offscreen (OSMesa, no display) to a PNG");
  addViewerOptions(*cmd, *o, true);
  cmd->get_option("--grab")->required();
  cmd->callback([o, cmd] {
    PreparedViewer p = prepare(*o, *cmd, true);
    ui::runOffscreen(*p.app, p.run);
    std::cout << "screenshot " << p.run.windowWidth << "x" << p.run.windowHeight << " -> " << o->grabPath
              << (p.app->reading() ? ", reading layout" : "") << "\n";
  });
}

}  // namespace corridor::app
