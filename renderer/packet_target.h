#pragma once
// Which SIMD instruction set the renderer's ray packets run on (chosen at run time by Google
// Highway), for reports such as `corridor bench`. The packets themselves are private to the renderer.

namespace corridor::kernels {

// Lanes per packet on the dispatched target (rays integrated together).
int packetWidth();
// Name of the target the packets dispatch to now ("AVX2", "SSE4", ...).
const char* packetTargetName();

}  // namespace corridor::kernels
