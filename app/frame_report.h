#pragma once
// FrameStats as JSON, shared by render --stats and bench.
#include <nlohmann/json.hpp>

#include "renderer/frame_stats.h"

namespace corridor::app {

nlohmann::json statsToJson(const FrameStats& s);

}  // namespace corridor::app
