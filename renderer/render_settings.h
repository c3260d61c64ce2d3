#pragma once
// Everything a frame reads at its start. The UI and the command line edit this struct; the renderer
// never keeps a pointer to it.
#include <string>

namespace corridor {

enum class RenderMode {
  Basic,    // every step sampled, no skipping: the definition of the correct image
  Exact,    // bit-identical to Basic, skipping only samples in space cells
  Preview,  // the acceleration corridor: footprint rays start at a projected cell, small edge error
  Oracle,   // rays start at the true first hit (needs a Basic depth buffer): the bound on space leaping
};

// How a footprint pixel's start distance is derived from the projected cell.
enum class CorridorStart {
  ReuseDistance,  // the paper: the first ray's distance, reused unchanged
  OwnEntry,       // each pixel's own ray entry into the projected cell (a slab test per pixel)
};

struct CorridorSettings {
  CorridorStart start = CorridorStart::OwnEntry;
  // Start footprint rays this many voxel sizes (cube root of the voxel volume) before their start:
  // the bypassed boundary cells of the paper's Figure 4 lie just in front of the projected cell, so
  // a one-voxel guard removes most of the preview error for a few extra cell checks (corridor report).
  double guardVoxels = 1.0;
  int edgeRecheckPx = 0;  // footprint pixels within this many pixels of the outline cast their own ray
  // Edge of the projected block in cells (odd, 1..7): 1 projects the first non-space cell itself, as in
  // the paper; 3 projects the 3x3x3 cells centred on it, so one searching ray fills about 9x the pixels,
  // and footprint rays start at their entry into the block, a cell before the projected cell.
  int blockCells = 1;
  // Frame-to-frame reuse (perspective): the previous preview frame's first non-space samples,
  // reprojected into this camera, give each pixel a start hint (the nearest reprojected within about
  // 3 pixels). The ray starts a guard before it where the previous frame saw space along the way and
  // the cells every half guard up to 8 guards before the start are space (renderer.cpp,
  // verifiedHintStart); otherwise the pixel falls back to the corridor, as every pixel of a first frame
  // and after a jump (the eye moved more than 8 voxels or turned more than 10 degrees) does. Off by
  // default: in this build the checks cost more than the searches they save (README, issue 9).
  bool reuseHints = false;
  // Preview rays walk at most this many samples from their start before the kernel takes them
  // (renderer/clear_walk.h): the kernel starts at the sample before the first one that may be
  // visible. The same pixels and depths, fewer kernel passes over the transparent samples in front of
  // a wall. 0: off. Not with reuseHints, whose hints are each ray's own first non-space sample.
  int clearWalkSamples = 16;
  bool operator==(const CorridorSettings&) const = default;
};

struct RenderSettings {
  RenderMode mode = RenderMode::Preview;
  int width = 256, height = 256;
  double stepMm = 0.0;          // <= 0: half the smallest voxel spacing
  bool shading = true;          // gradients and Blinn-Phong headlight; off = emission/absorption only
  double opacityCutoff = 0.98;  // early ray termination
  int threads = 0;              // <= 0: all hardware threads
  int tileSize = 64;            // image tiles scheduled across threads; preview footprints clip to tiles
  CorridorSettings corridor;
  // Integrate rays in SIMD packets (renderer/ray_packets.h). The image and the statistics are
  // bit-identical either way (tested); off runs the scalar reference kernels.
  bool packets = true;
  // The kernels read the HU samples from a bricked copy (renderer/sample_bricks.h: 8^3 cells per brick
  // with a one-voxel apron), built once per volume at the first frame that asks for it; off reads
  // Volume::hu. The same samples either way, so the same image and statistics.
  bool brickedSamples = false;
  // Exact, preview and oracle integrate each group of 16 rays either with basic's kernel or with the
  // skipping kernel, whichever the group above it in the tile found to take less work (renderer.cpp,
  // KernelChoice). The image is the same either way (tested); only the time and the counters change.
  // Off: the skipping kernel for every ray. Reuse hints need the skipping kernel's first non-space
  // samples, so they leave it off.
  bool kernelChoice = true;
  // Every field: a frame rendered with equal settings is the same image (the viewer relies on it).
  bool operator==(const RenderSettings&) const = default;
};

const char* toString(RenderMode mode);
bool parseRenderMode(const std::string& text, RenderMode& mode);

}  // namespace corridor
