#pragma once
// Private to the renderer (and its tests): preview's clear-sample walk. A ray about to be integrated
// from sample k0 walks its samples k0, k0 + 1, ... and may be integrated from the sample before the
// first one whose value is not below Grid::segmentClearBelow instead: every segment between two
// samples below it reads only zero nodes of the segment table and composites nothing, so the pixel
// and its depth are those integrating from k0 gives, bit for bit. What changes is the work: the
// transparent samples in the non-space cells in front of a wall (a cell is non-space when any of its
// voxels may be visible, so rays cross about a cell of them) are walked here, a value each, instead
// of taking a full kernel pass each (the gradient, lookup and compositing masks of every lane).
// walkClearSamples is the scalar reference; walkClearPacket walks a packet of rays in SIMD lanes
// (Highway's run-time dispatch) with the same IEEE operations in the same order as locate() and
// trilinear(), two samples per pass (their gathers overlap), so both return the same samples and counts.
// Every walked sample is sampled: checking its cell first (a space cell's samples are below) measured
// slower, the code's gather standing between the sample and its value.
#include <cstdint>

#include "renderer/ray_kernels.h"

namespace corridor {

// Per-frame constants of the walk.
struct ClearWalk {
  int maxSamples = 0;  // samples a ray walks at most; 0: no walk
};

// The sample to integrate from instead of k0 (k0 <= result <= ray.count): the sample before the first
// of k0 .. k0 + maxSamples - 1 whose value is not below g.segmentClearBelow (k0 when that is k0), else
// the last walked sample, or ray.count when the walk reached the ray's end. Counts the walk's samples
// in c.
int64_t walkClearSamples(const kernels::Grid& g, const kernels::Ray& ray, int64_t k0, const ClearWalk& w,
                         kernels::Counters& c);

// walkClearSamples for rays[0 .. n) (n <= packetWidth()), updating k0[i] where walk[i] is set, with the
// same results and counts. The grid must satisfy kernels::packetsSupport, every ray packetFits.
void walkClearPacket(const kernels::Grid& g, const kernels::Ray* rays, int64_t* k0, const bool* walk, int n,
                     const ClearWalk& w, kernels::Counters& c);

}  // namespace corridor
