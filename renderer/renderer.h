#pragma once
// The CPU volume ray caster: basic, exact, corridor preview and oracle modes over one code path.
#include <atomic>
#include <functional>
#include <memory>
#include <vector>

#include "renderer/camera.h"
#include "renderer/cell_grid.h"
#include "renderer/frame_stats.h"
#include "renderer/image.h"
#include "renderer/render_settings.h"
#include "renderer/transfer_function.h"
#include "renderer/volume.h"

namespace corridor {

class GradientBricks;  // renderer/gradient_bricks.h, private to the renderer
class SampleBricks;    // renderer/sample_bricks.h, private to the renderer

// Pixel rectangle of one finished image tile: columns [x0, x1), rows [y0, y1), row 0 at the top.
struct TileRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

// Optional hooks for interactive use: a cancel flag checked between tiles, and callbacks after each
// tile (called from worker threads) so a viewer can show a frame progressively. When onTileDone runs,
// every pixel of `rect` in the output image is final for this frame; other tiles may still be written.
// tilesDone counts finished tiles; calls may arrive out of order across threads (keep the largest).
struct RenderControl {
  const std::atomic<bool>* cancel = nullptr;
  std::function<void(int tilesDone, int tilesTotal)> onTile;
  std::function<void(const TileRect& rect)> onTileDone;
  // When set (one entry per tile, raster order): only tiles marked non-zero are cast; the others' pixels
  // in the output image are left as they were (renderer/refined_frame.h casts tiles again this way).
  const std::vector<uint8_t>* tileMask = nullptr;
  // When set (one entry per pixel, row-major, width * height): only pixels marked non-zero are cast
  // and written; the others keep the output image's colour and depth (renderer/reprojection.h casts
  // the pixels it cannot reuse this way). Tiles without a marked pixel are skipped. Cast pixels go the
  // mode's own way (preview rays still start from the corridor); the frame is no reuseHints source.
  const std::vector<uint8_t>* pixelMask = nullptr;
};

// The order in which a frame's tilesX x tilesY tiles (tileSize pixels, clipped to width x height) are
// cast: nearest the image centre first (where the eye is), ties in raster order. Render threads take
// the next tile of this list as they become free, so with one thread tiles finish in this order.
std::vector<int> tileCastOrder(int tilesX, int tilesY, int tileSize, int width, int height);

class Renderer {
 public:
  Renderer();
  ~Renderer();
  // The volume is shared, never copied; classification reruns on the next frame.
  void setVolume(std::shared_ptr<const Volume> volume);
  // Takes effect at the next frame; setting the same function again costs nothing. Cells are
  // re-classified only when TransferLut::transparentSetHash changes (which table entries have zero
  // opacity), so editing colours, or opacities that stay above zero, never reclassifies.
  void setTransferFunction(const TransferFunction& tf);
  const Volume* volume() const { return volume_.get(); }
  const TransferFunction& transferFunction() const { return tf_; }
  // Classify now, and set up the shading gradients if `shading` (normally both happen at the first
  // frame that needs them), so a viewer can do it off the UI thread. Returns the time in ms. Gradient
  // bricks themselves are built lazily, by the rays that shade in them.
  double prepare(int threads = 0, bool shading = false);
  // Re-lays the samples in bricks now (RenderSettings::brickedSamples; normally the first frame with it
  // on does it). Returns the time in ms, 0 if they were laid out already.
  double prepareSampleBricks(int threads = 0);
  const CellGrid& cells() const { return cells_; }

  // Renders one frame. Oracle mode needs oracleDepth, the depth buffer of a Basic render of the same
  // view at the same size: without it render() throws std::invalid_argument (renderOracle provides
  // it). Returns false if cancelled (the image then holds the tiles finished so far).
  bool render(const Camera& camera, const RenderSettings& settings, Image& out, FrameStats& stats,
              const Image* oracleDepth = nullptr, const RenderControl& control = {});

  // The oracle frame (settings.mode is ignored): each ray starts at its true first hit, taken from the
  // Basic frame of this camera and settings. Pass that frame as `basic` if the caller already rendered
  // it (bench and report compare against it); otherwise it is rendered here first. stats and the
  // returned value are the oracle frame's alone (its ms excludes the Basic frame).
  bool renderOracle(const Camera& camera, const RenderSettings& settings, Image& out, FrameStats& stats,
                    const Image* basic = nullptr, const RenderControl& control = {});

  // The step the frame will use for these settings, in mm.
  double effectiveStepMm(const RenderSettings& settings) const;

  // Tests: per pixel of the last frame, the distance (mm from the eye) at which a ray that took a
  // reused hint started; NaN for every other pixel. Empty unless the frame reused hints.
  const std::vector<float>& lastHintStarts() const { return hintStarts_; }

 private:
  // Each stage runs only when its inputs changed; each returns true if it ran.
  bool ensureLut(double stepMm);
  bool ensureClassified(int threads);
  bool ensureGradients();
  bool ensureSampleBricks(int threads);
  // Fills hints_ from hintSource_ for this camera; false when there is none (first frame, a jump,
  // another size or projection).
  bool buildHints(const Camera& camera, const CameraFrame& frame, int width, int height, int threads);

  std::shared_ptr<const Volume> volume_;
  TransferFunction tf_;
  CellGrid cells_;
  std::unique_ptr<GradientBricks> gradients_;   // never null; set up on a volume's first shaded frame
  std::unique_ptr<SampleBricks> sampleBricks_;  // never null; built on a volume's first bricked frame
  TransferLut lut_;
  double lutStep_ = -1;          // < 0: the LUT is stale (new transfer function)
  uint64_t classifiedHash_ = 0;  // transparent set the cells were classified for
  bool classified_ = false;
  // The last preview frame that reused hints (or could have): its camera and each pixel's first
  // non-space sample (mm from the eye; +inf where none).
  struct HintSource {
    bool valid = false;
    Camera camera;
    int width = 0, height = 0;
    std::vector<float> depth;
  };
  HintSource hintSource_;
  std::vector<float> hints_;       // this frame's start hint per pixel, mm from the eye; +inf = none
  std::vector<float> hintStarts_;  // see lastHintStarts
  std::vector<float> entryDepth_;  // this frame's first non-space samples, becoming hintSource_.depth
  double gradientSetupMs_ = 0;
  Image oracleBasic_;  // renderOracle: the Basic frame it renders when the caller has none
};

}  // namespace corridor
