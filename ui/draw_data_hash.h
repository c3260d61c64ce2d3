#pragma once
// A hash of ImGui's output (vertices, indices, commands): equal hashes draw the same pixels, so the
// viewer presents the panel only when its hash changed.
#include <cstdint>

struct ImDrawData;

namespace corridor::ui {

uint64_t drawDataHash(const ImDrawData* data);

}  // namespace corridor::ui
