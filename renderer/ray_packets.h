#pragma once
// Private to the renderer (and its tests): ray packets, the SIMD form of kernels::integrateBasic and
// kernels::integrateExact (without a first-hit callback). Each lane of a packet is one ray at its
// own sample index and performs the same IEEE operations, in the same order, as the scalar kernel
// (no FMA, no approximate reciprocal, -ffp-contract=off), so a ray's colour, depth and counters are
// bit-identical whichever kernel integrates it. The instruction set is chosen at run time (Google
// Highway): EMU128 (any x86-64), SSE4 (4 lanes), AVX2 (8 lanes) and AVX-512 (16 lanes).
#include <cstdint>
#include <vector>

#include "renderer/packet_target.h"  // packetWidth, packetTargetName
#include "renderer/ray_kernels.h"

namespace corridor::kernels {

// Upper bound on packetWidth() for every target.
constexpr int kMaxPacketLanes = 16;

// Sanitizer builds check every gathered lane's bytes against AddressSanitizer's shadow memory before the
// gather (checkGatheredBytes): ASan does not instrument the x86 gather instructions of the SSE4, AVX2 and
// AVX-512 packets, so an out-of-bounds lane would otherwise go unseen.
#if defined(__SANITIZE_ADDRESS__)
#define CORRIDOR_CHECK_GATHERS 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define CORRIDOR_CHECK_GATHERS 1
#endif
#endif
#ifndef CORRIDOR_CHECK_GATHERS
#define CORRIDOR_CHECK_GATHERS 0
#endif
#if CORRIDOR_CHECK_GATHERS
// Reports (as ASan reports a bad load, and aborts) the first of `lanes` lanes whose `bytes` bytes at
// base + byteOffsets[lane] are not all addressable.
void checkGatheredBytes(const void* base, const int32_t* byteOffsets, int lanes, int bytes);
#endif

// True when the grid's index arithmetic fits the packets' 32-bit lanes (volumes below about 700 million
// voxels) and each voxel has an x neighbour (dims.x > 1); otherwise rays stay on the scalar kernels.
bool packetsSupport(const Grid& g);
// True when a ray's samples fit the packets' 32-bit sample index.
inline bool packetFits(const Ray& ray) {
  return ray.count < (int64_t(1) << 30);
}

// Integrates n <= packetWidth() rays, ray i from sample k0[i], exactly as integrateBasic<shade>
// (skipping = false) or integrateExact<shade> with no callback (skipping = true) would, adding
// to acc[i] and c. Every ray must satisfy packetFits and the grid packetsSupport.
void integratePacket(const Grid& g, const Ray* rays, const int64_t* k0, int n, bool skipping, bool shade,
                     const Shading& sh, Accum* acc, Counters& c);

// Targets the packet kernels were compiled for that this CPU can run, best last.
std::vector<int64_t> packetTargets();
// Tests: dispatch to `target` only (one of packetTargets()); 0 returns to the best supported target.
void forcePacketTarget(int64_t target);

}  // namespace corridor::kernels
