#pragma once
// Per-frame instrumentation: what it cost and which stages ran.
#include <cstdint>

namespace corridor {

struct FrameStats {
  double ms = 0;                     // wall time of render(), classification included
  double classifyMs = 0;             // 0 when classification was not needed this frame
  double gradientBuildMs = 0;        // 0 unless this frame set up the (lazily filled) gradient bricks
  double hintBuildMs = 0;            // reprojecting the previous frame's first hits (reuseHints)
  double sampleBricksMs = 0;         // 0 unless this frame re-laid the samples in bricks (brickedSamples)
  uint64_t gradientBricksBuilt = 0;  // gradient bricks this frame's rays built (GradientBricks)
  uint64_t raysCast = 0;             // pixels rendered
  uint64_t raysHitVolume = 0;        // rays whose path intersects the volume box
  // Rays that stepped through space cells themselves (sample by sample or by brick leaps) from the
  // volume entry: they started at sample 0 (searching, or a start that clamped to it) and their first
  // sample in a non-space cell is a later one, or none. The paper's "rays traversed through space";
  // footprint, hinted and oracle rays that start near the wall do not count. Basic never looks at
  // cells: 0.
  uint64_t raysTraversedSpace = 0;
  uint64_t raysHinted = 0;           // preview rays that started from a reused hint (reuseHints)
  uint64_t raysIntegratedBasic = 0;  // rays of a skipping mode whose group the kernel choice gave basic
  uint64_t cellsProjected = 0;       // corridor footprints placed
  uint64_t footprintPixels = 0;      // distance-buffer entries filled by footprints
  uint64_t footprintTemplates = 0;   // parallel projection: one per frame; perspective: 0
  uint64_t samples = 0;              // trilinear samples taken (classification + compositing)
  uint64_t shadedSamples = 0;        // samples whose gradient and lighting were computed
  uint64_t colourLookups = 0;        // samples with non-zero opacity composited (none behind the cutoff)
  uint64_t cellChecks = 0;           // cell-code lookups
  uint64_t brickLeaps = 0;           // jumps across empty bricks
  double enlargementFactor = 0;      // voxel size / pixel size at the median first-hit depth
  // Stages that ran this frame (the scene's settings decide).
  bool ranClassification = false;  // the transparent set (TransferLut::transparentSetHash) changed
  bool ranGradientBuild = false;   // gradient store set up: once per volume, only if shading
  bool ranGradients = false;
  bool ranCorridor = false;
  bool tilesCancelled = false;  // render() returned early on request

  // Adds another part's counters (rays, cells, samples): how tiles combine into a frame.
  void addCounters(const FrameStats& o) {
    raysCast += o.raysCast;
    raysHitVolume += o.raysHitVolume;
    raysTraversedSpace += o.raysTraversedSpace;
    raysHinted += o.raysHinted;
    raysIntegratedBasic += o.raysIntegratedBasic;
    cellsProjected += o.cellsProjected;
    footprintPixels += o.footprintPixels;
    samples += o.samples;
    shadedSamples += o.shadedSamples;
    colourLookups += o.colourLookups;
    cellChecks += o.cellChecks;
    brickLeaps += o.brickLeaps;
  }

  double samplesPerRay() const { return raysCast ? double(samples) / double(raysCast) : 0; }
  double hintedShare() const { return raysCast ? double(raysHinted) / double(raysCast) : 0; }
  double spaceTraversalShare() const { return raysCast ? double(raysTraversedSpace) / double(raysCast) : 0; }
  double meanFootprintPx() const {
    return cellsProjected ? double(footprintPixels) / double(cellsProjected) : 0;
  }
};

}  // namespace corridor
