#pragma once
// Which SIMD instruction set the renderer's ray packets run on (chosen at run time by Google
// Highway), for reports such as `corridor bench`. The packets themselves are private to the renderer.

namespace corridor::kernels {

// Lanes per packet on the dispatched target (rays integrated together).
int packetWidth();
// Name of the target the packets dispatch to now ("AVX2", "SSE4", ...).
const char* packetTargetName();
// Runs the packets on the instruction set named (any case: "AVX3" or "AVX512", "AVX2", "SSE4",
// "SCALAR", as packetTargetName() names them), or on the best again with "best"; false (nothing
// changed) when this build or CPU has no such target. For benchmarks: the dispatch is process-wide.
bool selectPacketTarget(const char* name);

}  // namespace corridor::kernels
