#pragma once
// The CPU volume ray caster: basic, exact, corridor preview and oracle modes over one code path.
#include <atomic>
#include <functional>
#include <memory>

#include "renderer/camera.h"
#include "renderer/cell_grid.h"
#include "renderer/frame_stats.h"
#include "renderer/gradient_bricks.h"
#include "renderer/image.h"
#include "renderer/render_settings.h"
#include "renderer/transfer_function.h"
#include "renderer/volume.h"

namespace corridor {

// Optional hooks for interactive use: a cancel flag checked between tiles, and a callback after each
// tile (called from worker threads) so a viewer can show a frame progressively.
struct RenderControl {
  const std::atomic<bool>* cancel = nullptr;
  std::function<void(int tilesDone, int tilesTotal)> onTile;
};

class Renderer {
 public:
  Renderer();
  ~Renderer();
  // The volume is shared, never copied; classification reruns on the next frame.
  void setVolume(std::shared_ptr<const Volume> volume);
  // Takes effect at the next frame; setting the same function again costs nothing, and cells are
  // re-classified only if the opacity part changed.
  void setTransferFunction(const TransferFunction& tf);
  const Volume* volume() const { return volume_.get(); }
  const TransferFunction& transferFunction() const { return tf_; }
  // Classify now, and set up the shading gradients if `shading` (normally both happen at the first
  // frame that needs them), so a viewer can do it off the UI thread. Returns the time in ms. Gradient
  // bricks themselves are built lazily, by the rays that shade in them.
  double prepare(int threads = 0, bool shading = false);
  const CellGrid& cells() const { return cells_; }

  // Renders one frame. Oracle mode needs oracleDepth: the depth buffer of a Basic render of the same
  // view. Returns false if cancelled (the image then holds the tiles finished so far).
  bool render(const Camera& camera, const RenderSettings& settings, Image& out, FrameStats& stats,
              const Image* oracleDepth = nullptr, const RenderControl& control = {});

  // The step the frame will use for these settings, in mm.
  double effectiveStepMm(const RenderSettings& settings) const;

 private:
  // Each stage runs only when its inputs changed; each returns true if it ran.
  bool ensureLut(double stepMm);
  bool ensureClassified(int threads);
  bool ensureGradients();

  std::shared_ptr<const Volume> volume_;
  TransferFunction tf_;
  CellGrid cells_;
  GradientBricks gradients_;  // set up on the first shaded frame of a volume, filled brick by brick
  TransferLut lut_;
  double lutStep_ = -1;              // < 0: the LUT is stale (new transfer function)
  uint64_t classifiedHash_ = 0;      // transparent set the cells were classified for
  bool classified_ = false;
  double gradientSetupMs_ = 0;
};

}  // namespace corridor
